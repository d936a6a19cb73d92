//! The key=value codec at the edges: a state as text (`a=1&b=2,3`), as URLs, the
//! CLI's `--set`, the embed API, copy-link, the texts' preset links and the
//! exercises' solution states write it. Inside the program values stay typed; the
//! settings parse and print one value each (`crate::state::settings`, `crate::state::params`).

/// `a=1&b=2,3` as pairs (no percent-decoding: the registry's own states; the page
/// decodes its URL first).
pub fn pairs(query: &str) -> Vec<(&str, &str)> {
    query.split('&').filter(|p| !p.is_empty()).map(|p| p.split_once('=').unwrap_or((p, ""))).collect()
}

/// Pairs as a query, the inverse of [`pairs`] for keys and values without `&` or `=`.
pub fn join<K: AsRef<str>, V: AsRef<str>>(pairs: &[(K, V)]) -> String {
    pairs.iter().map(|(k, v)| format!("{}={}", k.as_ref(), v.as_ref())).collect::<Vec<_>>().join("&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_and_back() {
        assert_eq!(pairs("a=1&b=2,3&&c"), [("a", "1"), ("b", "2,3"), ("c", "")]);
        assert_eq!(join(&pairs("a=1&b=2,3")), "a=1&b=2,3");
        assert_eq!(join::<&str, &str>(&[]), "");
    }
}
