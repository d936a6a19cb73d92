//! A small static file server for `dist/` on 127.0.0.1: correct MIME types (the
//! browser compiles wasm while it downloads only as `application/wasm`) and the
//! pre-compressed copies: `.br` when the browser accepts brotli, else `.gz` when it
//! accepts gzip, else the file itself.

use anyhow::{Context, Result};
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};

pub fn serve(dist: &Path, port: u16) -> Result<()> {
    let listener = TcpListener::bind(("127.0.0.1", port))
        .with_context(|| format!("cannot listen on 127.0.0.1:{port} (in use? try --port N)"))?;
    println!("shadowlab site: open http://127.0.0.1:{port}/index.html  (Ctrl-C stops)");
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let dist = dist.to_path_buf();
        std::thread::spawn(move || {
            if let Err(e) = handle(stream, &dist) {
                // A client that hangs up mid-response is no error of the server's.
                use std::io::ErrorKind::{BrokenPipe, ConnectionAborted, ConnectionReset};
                if !matches!(e.kind(), BrokenPipe | ConnectionReset | ConnectionAborted) {
                    eprintln!("serve: {e}");
                }
            }
        });
    }
    Ok(())
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        Some("ttf") => "font/ttf",
        Some("json") => "application/json",
        _ => "application/octet-stream",
    }
}

/// The file for a URL path, never outside `dist`.
fn resolve(dist: &Path, url_path: &str) -> Option<PathBuf> {
    let path = url_path.split(['?', '#']).next().unwrap_or("/");
    let mut file = dist.to_path_buf();
    for c in Path::new(path.trim_start_matches('/')).components() {
        match c {
            Component::Normal(part) => file.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    file.is_file().then_some(file)
}

/// Whether an `Accept-Encoding` value (lower case) accepts `coding`: listed, or
/// `*`, and not with `q=0`.
fn accepts(accept_encoding: &str, coding: &str) -> bool {
    let q_of = |name: &str| {
        accept_encoding.split(',').find_map(|item| {
            let mut parts = item.split(';').map(str::trim);
            (parts.next() == Some(name)).then(|| {
                parts
                    .find_map(|p| p.strip_prefix("q="))
                    .and_then(|q| q.trim().parse::<f32>().ok())
                    .unwrap_or(1.0)
            })
        })
    };
    q_of(coding).or_else(|| q_of("*")).is_some_and(|q| q > 0.0)
}

fn handle(mut stream: TcpStream, dist: &Path) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    let mut accept_encoding = String::new();
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" || line == "\n" {
            break;
        }
        let lower = line.to_ascii_lowercase();
        if let Some(value) = lower.strip_prefix("accept-encoding:") {
            accept_encoding.push_str(value.trim());
            accept_encoding.push(',');
        }
    }
    let mut parts = request.split_whitespace();
    let (method, path) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    if method != "GET" && method != "HEAD" {
        return stream
            .write_all(b"HTTP/1.1 405 Method Not Allowed\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    }
    let Some(file) = resolve(dist, path) else {
        let body = b"404: not in dist/\n";
        stream.write_all(format!("HTTP/1.1 404 Not Found\r\nContent-Type: text/plain\r\nContent-Length: {}\r\nConnection: close\r\n\r\n", body.len()).as_bytes())?;
        return stream.write_all(body);
    };
    // Brotli first, gzip next, the file itself last: the first copy that exists
    // in an encoding the browser accepts.
    let copy = [("br", "br"), ("gz", "gzip")].into_iter().find_map(|(ext, coding)| {
        let path = PathBuf::from(format!("{}.{ext}", file.display()));
        (accepts(&accept_encoding, coding) && path.is_file()).then_some((path, coding))
    });
    let (body, encoding) = match copy {
        Some((path, coding)) => (std::fs::read(&path)?, format!("Content-Encoding: {coding}\r\n")),
        None => (std::fs::read(&file)?, String::new()),
    };
    let cache = if crate::wasm::Build::ALL.iter().any(|b| file.starts_with(dist.join(b.dir()))) {
        "public, max-age=3600"
    } else {
        "no-cache"
    };
    let header = format!(
        "HTTP/1.1 200 OK\r\nContent-Type: {}\r\n{encoding}Content-Length: {}\r\nCache-Control: {cache}\r\nVary: Accept-Encoding\r\nConnection: close\r\n\r\n",
        content_type(&file),
        body.len()
    );
    stream.write_all(header.as_bytes())?;
    if method == "GET" {
        stream.write_all(&body)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_inside_dist() {
        let dir = std::env::temp_dir().join(format!("site-serve-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("en")).unwrap();
        std::fs::write(dir.join("index.html"), "x").unwrap();
        std::fs::write(dir.join("en/a.html"), "x").unwrap();
        assert_eq!(resolve(&dir, "/"), Some(dir.join("index.html")));
        assert_eq!(resolve(&dir, "/en/a.html?light=1,2,3"), Some(dir.join("en/a.html")));
        assert_eq!(resolve(&dir, "/../etc/passwd"), None);
        assert_eq!(resolve(&dir, "/en/../../x"), None);
        assert_eq!(resolve(&dir, "/missing.html"), None);
    }

    #[test]
    fn accept_encoding_is_read_with_its_weights() {
        let chrome = "gzip, deflate, br, zstd";
        assert!(accepts(chrome, "br") && accepts(chrome, "gzip"));
        assert!(!accepts("gzip, deflate", "br"));
        assert!(!accepts("br;q=0, gzip", "br") && accepts("br;q=0, gzip", "gzip"));
        assert!(accepts("*", "br") && !accepts("*;q=0", "gzip"));
        assert!(accepts("gzip;q=0.5", "gzip"));
        assert!(!accepts("", "gzip"));
    }
}
