// Nothing calls the renderer until the CLI's `demo` command is written.
#[allow(dead_code)]
mod render;

fn main() {}
