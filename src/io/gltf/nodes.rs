//! The node tree: each node's parent and its world matrix in the rest pose of the tree.

use super::GltfError;
use glam::DMat4;

/// Parents and world matrices of every node, in node order.
pub struct NodeTree {
    pub parents: Vec<Option<usize>>,
    pub world: Vec<DMat4>,
}

impl NodeTree {
    /// Builds the tree; a node listed as the child of two nodes, or a cycle, is an error.
    pub fn new(document: &gltf::Document) -> Result<NodeTree, GltfError> {
        let count = document.nodes().len();
        let mut parents = vec![None; count];
        for node in document.nodes() {
            for child in node.children() {
                if let Some(first) = parents[child.index()].replace(node.index()) {
                    return Err(GltfError::Malformed {
                        message: format!(
                            "nodes[{}] is a child of both nodes[{first}] and nodes[{}]",
                            child.index(),
                            node.index()
                        ),
                    });
                }
            }
        }
        let local: Vec<DMat4> = document.nodes().map(|n| local_matrix(&n)).collect();
        let world = (0..count)
            .map(|n| world_matrix(n, &parents, &local))
            .collect::<Result<_, _>>()?;
        Ok(NodeTree { parents, world })
    }

    /// The nearest ancestor of `node` for which `is_wanted` holds.
    pub fn nearest_ancestor(
        &self,
        node: usize,
        is_wanted: impl Fn(usize) -> bool,
    ) -> Option<usize> {
        let mut current = self.parents[node];
        while let Some(n) = current {
            if is_wanted(n) {
                return Some(n);
            }
            current = self.parents[n];
        }
        None
    }
}

fn local_matrix(node: &gltf::Node) -> DMat4 {
    let m = node.transform().matrix();
    DMat4::from_cols_array_2d(&m.map(|column| column.map(f64::from)))
}

fn world_matrix(
    node: usize,
    parents: &[Option<usize>],
    local: &[DMat4],
) -> Result<DMat4, GltfError> {
    let mut matrix = local[node];
    let mut current = parents[node];
    let mut steps = 0;
    while let Some(parent) = current {
        steps += 1;
        if steps > parents.len() {
            return Err(GltfError::Malformed {
                message: format!("nodes[{node}] is its own ancestor"),
            });
        }
        matrix = local[parent] * matrix;
        current = parents[parent];
    }
    Ok(matrix)
}
