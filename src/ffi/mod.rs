//! The C ABI. Shared glue lives here (last error, the panic boundary, pointer and slice
//! checks, the progress adapter); each C object family has its own file.
//!
//! Every exported function runs its body through [`boundary`], which catches panics, turns
//! errors into a `cagecast_status` and records the message for `cagecast_last_error()`.
//! Out-parameters are written only on success.

mod binding;
mod cage;
mod envelope;
mod inside;
mod layout;
mod measure;
mod mesh;
mod prepare;
mod repair;
mod skeleton;
mod skin_fit;
mod status;
mod threads;

pub use binding::*;
pub use cage::*;
pub use envelope::*;
pub use inside::*;
pub use layout::*;
pub use measure::*;
pub use mesh::*;
pub use prepare::*;
pub use repair::*;
pub use skeleton::*;
pub use status::cagecast_status;
pub use threads::*;

use crate::progress::Progress;
use crate::Error;
use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};

/// Major version of the library and header. A new major version may break the ABI; the
/// shared library's SONAME is `libcagecast.so.<major>`.
pub const CAGECAST_VERSION_MAJOR: u32 = 1;
/// Minor version of the library and header. A minor release only adds (calls, statuses,
/// struct fields at the end of a struct that carries `struct_size`).
pub const CAGECAST_VERSION_MINOR: u32 = 3;
/// Patch version of the library and header.
pub const CAGECAST_VERSION_PATCH: u32 = 4;
/// The header's version as one number, `MAJOR * 1000000 + MINOR * 1000 + PATCH` (1.0.0 is
/// 1000000); compare with `cagecast_version_number()` or pass to `cagecast_version_check`.
pub const CAGECAST_VERSION_NUMBER: u32 =
    CAGECAST_VERSION_MAJOR * 1000000 + CAGECAST_VERSION_MINOR * 1000 + CAGECAST_VERSION_PATCH;

/// Progress callback of long calls: `stage` names the stage ("cage", "bind", ...), `fraction`
/// is in [0, 1]. Return false to cancel; the call then returns `CAGECAST_CANCELLED` and writes
/// no output. It may be called from several worker threads at once, so it must be thread-safe.
/// `stage` is valid only during the call.
#[allow(non_camel_case_types)]
pub type cagecast_progress_fn = Option<
    unsafe extern "C" fn(stage: *const c_char, fraction: f64, user_data: *mut c_void) -> bool,
>;

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|cell| *cell.borrow_mut() = text);
}

/// A failure inside a C call: the status and its message.
#[derive(Debug)]
pub(crate) struct Failure {
    status: cagecast_status,
    message: String,
}

impl From<Error> for Failure {
    fn from(error: Error) -> Self {
        Failure {
            status: cagecast_status::of(&error),
            message: error.to_string(),
        }
    }
}

impl<E: Into<Error>> From<E> for Box<Failure> {
    fn from(error: E) -> Self {
        Box::new(Failure::from(error.into()))
    }
}

pub(crate) type CallResult = Result<(), Box<Failure>>;

pub(crate) fn failure(status: cagecast_status, message: impl Into<String>) -> Box<Failure> {
    Box::new(Failure {
        status,
        message: message.into(),
    })
}

/// Runs an exported function's body on the calling thread's workers
/// (`cagecast_worker_threads_set`): catches panics, maps errors to a status and records the
/// message; on success clears the last error.
pub(crate) fn boundary(body: impl FnOnce() -> CallResult) -> cagecast_status {
    let outcome = threads::on_callers_workers(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(body))
    });
    record(outcome)
}

/// [`boundary`] for a body that must run on the calling thread itself (one that changes the
/// thread's own settings).
pub(crate) fn boundary_on_caller(body: impl FnOnce() -> CallResult) -> cagecast_status {
    record(std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)))
}

/// The status of a body's outcome; records its message as the calling thread's last error.
fn record(outcome: std::thread::Result<CallResult>) -> cagecast_status {
    match outcome {
        Ok(Ok(())) => {
            set_last_error("");
            cagecast_status::CAGECAST_OK
        }
        Ok(Err(failure)) => {
            set_last_error(&failure.message);
            failure.status
        }
        Err(panic) => {
            let detail = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            set_last_error(&format!(
                "internal error in cagecast (please report with the input): {detail}"
            ));
            cagecast_status::CAGECAST_INTERNAL_ERROR
        }
    }
}

/// A borrowed input array: NULL is accepted only when `len` is 0.
pub(crate) unsafe fn input<'a, T>(
    ptr: *const T,
    len: usize,
    name: &str,
) -> Result<&'a [T], Box<Failure>> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(failure(
            cagecast_status::CAGECAST_NULL_ARGUMENT,
            format!("{name} is NULL but {len} elements were promised"),
        ));
    }
    if len
        .checked_mul(std::mem::size_of::<T>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            format!("{name}: {len} elements is too many"),
        ));
    }
    // SAFETY: the caller promises `len` readable elements at `ptr` (the header's contract).
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// A caller's output array that must hold at least `needed` elements of `capacity`.
pub(crate) unsafe fn output<'a, T>(
    ptr: *mut T,
    capacity: usize,
    needed: usize,
    name: &str,
) -> Result<&'a mut [T], Box<Failure>> {
    if needed == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(failure(
            cagecast_status::CAGECAST_NULL_ARGUMENT,
            format!("{name} is NULL"),
        ));
    }
    if capacity < needed {
        return Err(failure(
            cagecast_status::CAGECAST_BUFFER_TOO_SMALL,
            format!("{name} holds {capacity} elements but {needed} are needed"),
        ));
    }
    // SAFETY: the caller promises `capacity` writable elements at `ptr`.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, needed) })
}

/// An output that may be NULL (skipped); otherwise checked like [`output`].
pub(crate) unsafe fn optional_output<'a, T>(
    ptr: *mut T,
    capacity: usize,
    needed: usize,
    name: &str,
) -> Result<Option<&'a mut [T]>, Box<Failure>> {
    if ptr.is_null() {
        return Ok(None);
    }
    Ok(Some(unsafe { output(ptr, capacity, needed, name) }?))
}

/// A borrowed handle that must not be NULL.
pub(crate) unsafe fn handle<'a, T>(ptr: *const T, name: &str) -> Result<&'a T, Box<Failure>> {
    // SAFETY: a non-NULL handle was created by this library and not yet freed (the contract).
    unsafe { ptr.as_ref() }.ok_or_else(|| {
        failure(
            cagecast_status::CAGECAST_NULL_ARGUMENT,
            format!("{name} is NULL"),
        )
    })
}

/// Hands `value` to the caller as a new handle, which it frees with the type's `*_free`.
pub(crate) fn new_handle<T>(value: T) -> *mut T {
    Box::into_raw(Box::new(value))
}

/// Frees a handle made by [`new_handle`]; NULL is accepted and ignored.
pub(crate) unsafe fn free_handle<T>(ptr: *mut T) {
    if !ptr.is_null() {
        // SAFETY: created by `new_handle` and not freed before (the contract).
        drop(unsafe { Box::from_raw(ptr) });
    }
}

/// A struct that starts with `uint32_t struct_size` (the extensible structs of the header).
///
/// # Safety
/// Implementors are `#[repr(C)]` with `struct_size: u32` as their first field.
pub(crate) unsafe trait Extensible: Sized {
    /// The size this library writes into `struct_size` and expects from the caller.
    const SIZE: u32 = std::mem::size_of::<Self>() as u32;
}

/// Checks the `struct_size` at `ptr` (not NULL) before anything else of the struct is read:
/// a caller whose struct has another size (a build against another header, or a struct not
/// set up with its `*_init`) gets `CAGECAST_INVALID_ARGUMENT`.
unsafe fn check_struct_size<T: Extensible>(ptr: *const T, name: &str) -> CallResult {
    // SAFETY: `ptr` is not NULL and points to a struct whose first field is a u32 (the contract).
    let size = unsafe { ptr.cast::<u32>().read_unaligned() };
    if size != T::SIZE {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            format!(
                "{name}->struct_size is {size} but this library's struct is {} bytes; set it up with its *_init call",
                T::SIZE
            ),
        ));
    }
    Ok(())
}

/// An optional extensible input struct: NULL gives `None`; otherwise its size is checked.
pub(crate) unsafe fn sized_input<'a, T: Extensible>(
    ptr: *const T,
    name: &str,
) -> Result<Option<&'a T>, Box<Failure>> {
    if ptr.is_null() {
        return Ok(None);
    }
    unsafe { check_struct_size(ptr, name) }?;
    // SAFETY: non-NULL and of this library's size (checked above).
    Ok(unsafe { ptr.as_ref() })
}

/// An optional extensible out-parameter: NULL gives `None`; otherwise its size is checked.
pub(crate) unsafe fn sized_optional_output<'a, T: Extensible>(
    ptr: *mut T,
    name: &str,
) -> Result<Option<&'a mut T>, Box<Failure>> {
    if ptr.is_null() {
        return Ok(None);
    }
    unsafe { check_struct_size(ptr, name) }?;
    // SAFETY: non-NULL and of this library's size (checked above).
    Ok(unsafe { ptr.as_mut() })
}

/// A required extensible out-parameter whose size is checked; the caller writes the whole
/// struct (with `struct_size`) only on success.
pub(crate) unsafe fn sized_output<'a, T: Extensible>(
    ptr: *mut T,
    name: &str,
) -> Result<&'a mut T, Box<Failure>> {
    let out = unsafe { out_param(ptr, name) }?;
    unsafe { check_struct_size(out, name) }?;
    Ok(out)
}

/// Fills an extensible struct with `value` (its defaults or zeros, with `struct_size` set):
/// the body of every `*_init` call.
pub(crate) unsafe fn init_struct<T: Extensible>(
    ptr: *mut T,
    value: T,
    name: &str,
) -> cagecast_status {
    boundary(|| {
        *unsafe { out_param(ptr, name) }? = value;
        Ok(())
    })
}

/// A required out-parameter.
pub(crate) unsafe fn out_param<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Box<Failure>> {
    // SAFETY: the caller passes a valid, writable pointer or NULL.
    unsafe { ptr.as_mut() }.ok_or_else(|| {
        failure(
            cagecast_status::CAGECAST_NULL_ARGUMENT,
            format!("{name} is NULL"),
        )
    })
}

/// Wraps a C progress callback as a [`Progress`] for the duration of `body`.
pub(crate) fn with_progress<R>(
    callback: cagecast_progress_fn,
    user_data: *mut c_void,
    body: impl FnOnce(Progress) -> R,
) -> R {
    let user_data = UserData(user_data);
    let report = move |stage: &str, fraction: f64| -> bool {
        let Some(callback) = callback else {
            return true;
        };
        let stage = CString::new(stage).unwrap_or_default();
        // SAFETY: the header requires the callback to be callable from any thread with this user data.
        unsafe { callback(stage.as_ptr(), fraction, user_data.pointer()) }
    };
    body(Progress::new(&report))
}

/// The caller's user pointer, passed back to the callback on whichever thread reports.
#[derive(Clone, Copy)]
struct UserData(*mut c_void);

impl UserData {
    fn pointer(self) -> *mut c_void {
        self.0
    }
}

// SAFETY: the header documents that the callback and its user data must be thread-safe.
unsafe impl Send for UserData {}
// SAFETY: as above.
unsafe impl Sync for UserData {}

/// The library version as "MAJOR.MINOR.PATCH".
///
/// Statuses: none (cannot fail). Ownership: the string is static; do not free it.
/// Aliasing: none. Thread safety: callable from any thread at any time.
#[no_mangle]
pub extern "C" fn cagecast_version() -> *const c_char {
    static VERSION: &CStr = c"1.3.4";
    VERSION.as_ptr()
}

/// The loaded library's version as one number, `MAJOR * 1000000 + MINOR * 1000 + PATCH`, to
/// compare with the header's `CAGECAST_VERSION_NUMBER` (see `cagecast_version_check`).
///
/// Statuses: none (cannot fail). Ownership: no pointers. Aliasing: none. Thread safety:
/// callable from any thread at any time.
#[no_mangle]
pub extern "C" fn cagecast_version_number() -> u32 {
    CAGECAST_VERSION_NUMBER
}

/// Checks that the loaded library can serve a host compiled against the header of version
/// `header_version` (pass `CAGECAST_VERSION_NUMBER`, or use `CAGECAST_VERSION_CHECK()`). A
/// host should call it once when it loads, before any other call, and refuse to run on
/// failure. Compatible means: the same major version, and a library minor version at least
/// the header's (a newer minor only adds). Under major version 0 the minor versions must be
/// equal.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_VERSION_MISMATCH` (the message names both versions).
/// Ownership: no pointers. Aliasing: none. Thread safety: callable from any thread.
#[no_mangle]
pub extern "C" fn cagecast_version_check(header_version: u32) -> cagecast_status {
    boundary(|| check_version(header_version, CAGECAST_VERSION_NUMBER))
}

fn check_version(header: u32, library: u32) -> CallResult {
    let split = |v: u32| (v / 1000000, v / 1000 % 1000, v % 1000);
    let (h, l) = (split(header), split(library));
    let compatible = h.0 == l.0 && if h.0 == 0 { h.1 == l.1 } else { l.1 >= h.1 };
    if compatible {
        return Ok(());
    }
    let needed = if h.0 == 0 {
        format!("{}.{}.x", h.0, h.1)
    } else {
        format!("{}.x with x >= {}", h.0, h.1)
    };
    Err(failure(
        cagecast_status::CAGECAST_VERSION_MISMATCH,
        format!(
            "the host was compiled against cagecast {}.{}.{} but the loaded library is {}.{}.{}; it needs a library {needed}",
            h.0, h.1, h.2, l.0, l.1, l.2
        ),
    ))
}

/// The message of the last failed call on this thread ("" after a successful call).
///
/// Statuses: none (cannot fail). Ownership: the string belongs to the library and stays
/// valid until the next cagecast call on this thread; do not free it. Aliasing: none.
/// Thread safety: each thread has its own message.
#[no_mangle]
pub extern "C" fn cagecast_last_error() -> *const c_char {
    LAST_ERROR.with(|cell| cell.borrow().as_ptr())
}

/// The name of a status code ("CAGECAST_OPEN_SURFACE"), or "unknown status" for a number that
/// is not a status.
///
/// Statuses: none (cannot fail). Ownership: the string is static; do not free it.
/// Aliasing: none. Thread safety: callable from any thread at any time.
#[no_mangle]
pub extern "C" fn cagecast_status_name(status: i32) -> *const c_char {
    static NAMES: std::sync::OnceLock<Vec<(i32, CString)>> = std::sync::OnceLock::new();
    let names = NAMES.get_or_init(|| {
        cagecast_status::ALL
            .iter()
            .map(|&s| (s as i32, CString::new(s.name()).unwrap_or_default()))
            .collect()
    });
    names
        .iter()
        .find(|(code, _)| *code == status)
        .map_or(c"unknown status".as_ptr(), |(_, name)| name.as_ptr())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_catches_panics_and_records_messages() {
        let status = boundary(|| panic!("boom"));
        assert_eq!(status, cagecast_status::CAGECAST_INTERNAL_ERROR);
        let message = unsafe { CStr::from_ptr(cagecast_last_error()) }
            .to_str()
            .unwrap()
            .to_string();
        assert!(message.contains("boom"), "{message}");
        assert_eq!(boundary(|| Ok(())), cagecast_status::CAGECAST_OK);
        assert_eq!(
            unsafe { CStr::from_ptr(cagecast_last_error()) }.to_bytes(),
            b""
        );
    }

    #[test]
    fn input_and_output_checks() {
        assert!(unsafe { input::<f64>(std::ptr::null(), 0, "x") }
            .unwrap()
            .is_empty());
        assert_eq!(
            unsafe { input::<f64>(std::ptr::null(), 3, "x") }
                .err()
                .unwrap()
                .status,
            cagecast_status::CAGECAST_NULL_ARGUMENT
        );
        let mut buffer = [0u32; 2];
        let short = unsafe { output(buffer.as_mut_ptr(), 2, 3, "out") }
            .err()
            .unwrap();
        assert_eq!(short.status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
        assert_eq!(
            unsafe { output(buffer.as_mut_ptr(), 2, 2, "out") }
                .unwrap()
                .len(),
            2
        );
    }

    #[test]
    fn status_names_are_distinct_and_found() {
        let mut codes: Vec<i32> = cagecast_status::ALL.iter().map(|&s| s as i32).collect();
        codes.dedup();
        assert_eq!(codes.len(), cagecast_status::ALL.len());
        for status in cagecast_status::ALL {
            let name = unsafe { CStr::from_ptr(cagecast_status_name(status as i32)) };
            assert_eq!(name.to_str().unwrap(), status.name());
        }
        assert_eq!(
            unsafe { CStr::from_ptr(cagecast_status_name(12345)) }.to_bytes(),
            b"unknown status"
        );
    }

    #[test]
    fn version_check_refuses_another_major_or_an_older_minor() {
        assert!(check_version(1_000_000, 1_000_000).is_ok());
        assert!(
            check_version(1_000_000, 1_002_003).is_ok(),
            "a newer minor only adds"
        );
        let older = check_version(1_002_000, 1_000_000).unwrap_err();
        assert_eq!(older.status, cagecast_status::CAGECAST_VERSION_MISMATCH);
        assert!(
            older.message.contains("1.2.0") && older.message.contains("1.0.0"),
            "{}",
            older.message
        );
        let major = check_version(2_000_000, 1_000_000).unwrap_err();
        assert_eq!(major.status, cagecast_status::CAGECAST_VERSION_MISMATCH);
        let zero = check_version(2_000, 3_000).unwrap_err();
        assert!(zero.message.contains("0.2.x"), "{}", zero.message);
        assert_eq!(
            cagecast_version_check(CAGECAST_VERSION_NUMBER),
            cagecast_status::CAGECAST_OK
        );
        assert_eq!(cagecast_version_number(), CAGECAST_VERSION_NUMBER);
    }

    #[test]
    fn version_matches_the_crate() {
        let version = unsafe { CStr::from_ptr(cagecast_version()) }
            .to_str()
            .unwrap();
        assert_eq!(version, env!("CARGO_PKG_VERSION"));
        let macros =
            format!("{CAGECAST_VERSION_MAJOR}.{CAGECAST_VERSION_MINOR}.{CAGECAST_VERSION_PATCH}");
        assert_eq!(macros, env!("CARGO_PKG_VERSION"));
    }
}
