//! Files appear under their name only when complete: write to a `.partial` sibling, then
//! rename.

use std::path::{Path, PathBuf};

/// The temporary sibling of `path`: `NAME.partial` in the same directory (so the final
/// rename stays on one file system).
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}
