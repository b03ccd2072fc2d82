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

/// Whether any of `selectors` selects the object at `path`, as [`selects`] matches them.
pub fn any_selects(selectors: &[String], path: &str) -> bool {
    selectors.iter().any(|selector| selects(selector, path))
}

/// The first of `selectors` that selects none of `paths` (the meshes a file holds): a
/// misspelt name, which would otherwise read nothing of what was meant.
///
/// ```
/// use deformseg::io::object_path::first_unmatched;
/// let meshes = ["/Sheet/Grid".to_owned()];
/// let given = ["Grid".to_owned(), "Gird".to_owned()];
/// assert_eq!(first_unmatched(&given, &meshes), Some("Gird"));
/// ```
pub fn first_unmatched<'a>(selectors: &'a [String], paths: &[String]) -> Option<&'a str> {
    selectors
        .iter()
        .find(|selector| !paths.iter().any(|path| selects(selector, path)))
        .map(String::as_str)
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
