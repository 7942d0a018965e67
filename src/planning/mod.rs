//! The geometric facts a law is measured against, computed from the field
//! alone: today the shortest collision-free path, the denominator of
//! `path_ratio` and SPL.

mod boundary;
mod roots;
pub mod shortest_path;
mod tangents;
mod walls;

pub use shortest_path::{
    shortest_path, try_shortest_path, ShortestPath, ShortestPathError, ERROR_BOUND, MAX_OBSTACLES,
};
