//! An object of a scene (an Alembic archive's, a glTF document's nodes) named as `--object`
//! names it, by its path from the top or by its name; and a list of them in a message.
//!
//! A path is the names from the top down, each after a `/` (`/Sheet/Grid`), as Alembic stores
//! an object's full name and as [`crate::io::gltf`] builds one from the node hierarchy.

/// Whether `selector` (an `--object` value) selects the object at `path`, and so every object
/// under it: a selector that begins with `/` is a path from the top, matched whole names at
/// a time (`/Sheet` selects `/Sheet/Grid`, not `/Sheets/Grid`; `/` selects everything); any
/// other is an object's name, matched against each name along the path (`Grid` selects
/// `/Sheet/Grid` and anything under an object of that name).
///
/// ```
/// use deformseg::io::object_path::selects;
/// assert!(selects("/Sheet", "/Sheet/Grid"));
/// assert!(!selects("/Sheet", "/Sheets/Grid"));
/// assert!(selects("Grid", "/Sheet/Grid"));
/// assert!(selects("Sheet", "/Sheet/Grid"));
/// assert!(!selects("Gri", "/Sheet/Grid"));
/// assert!(selects("/", "/Sheet/Grid"));
/// assert!(!selects("", "/Sheet/Grid"));
/// ```
pub fn selects(selector: &str, path: &str) -> bool {
    if selector.starts_with('/') {
        let selector = selector.trim_end_matches('/');
        path.strip_prefix(selector)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('/'))
    } else {
        // An empty name is no object's (the path's first, empty, piece is not a name).
        !selector.is_empty() && path.split('/').skip(1).any(|name| name == selector)
    }
}

/// `items` joined by commas, the first ten of them, then "and N more" for the rest; "none"
/// when there are none.
pub fn first_ten(items: impl ExactSizeIterator<Item = String>) -> String {
    const SHOWN: usize = 10;
    let more = items.len().saturating_sub(SHOWN);
    let shown: Vec<String> = items.take(SHOWN).collect();
    match (shown.is_empty(), more) {
        (true, _) => "none".to_owned(),
        (false, 0) => shown.join(", "),
        (false, more) => format!("{} and {more} more", shown.join(", ")),
    }
}
