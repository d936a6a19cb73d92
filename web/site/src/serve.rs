//! A small static file server for `dist/`, on 127.0.0.1 unless `--host` says
//! otherwise: correct MIME types (the browser compiles wasm while it downloads only
//! as `application/wasm`) and the pre-compressed copies: `.br` when the browser
//! accepts brotli, else `.gz` when it accepts gzip, else the file itself. Only files
//! under `dist/` are served (no percent-decoding, so `%2e%2e` and `%2f` name no
//! file); GET and HEAD only; a request's head is at most [`MAX_HEAD`] bytes and must
//! arrive within [`READ_TIMEOUT`]; a thread per connection.

use anyhow::{Context, Result};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};

/// The most bytes of request line and headers read from one request.
pub const MAX_HEAD: u64 = 16 * 1024;
/// How long a client may take to send its request.
pub const READ_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);

pub fn serve(dist: &Path, host: &str, port: u16) -> Result<()> {
    let listener = TcpListener::bind((host, port))
        .with_context(|| format!("cannot listen on {host}:{port} (in use? try --port N)"))?;
    if !listener.local_addr().is_ok_and(|a| a.ip().is_loopback()) {
        eprintln!("serve: listening on {host}, reachable from other machines");
    }
    println!("shadowlab site: open http://{host}:{port}/index.html  (Ctrl-C stops)");
    serve_on(listener, dist)
}

/// Answer every connection to `listener` from `dist`.
pub fn serve_on(listener: TcpListener, dist: &Path) -> Result<()> {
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
    stream.set_read_timeout(Some(READ_TIMEOUT))?;
    let mut reader = BufReader::new(stream.try_clone()?.take(MAX_HEAD));
    let mut raw = Vec::new();
    reader.read_until(b'\n', &mut raw)?;
    if !raw.ends_with(b"\n") {
        // Longer than MAX_HEAD, or the client stopped mid-line.
        return stream
            .write_all(b"HTTP/1.1 414 URI Too Long\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    }
    let Ok(request) = String::from_utf8(raw) else {
        return stream
            .write_all(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    };
    let mut accept_encoding = String::new();
    loop {
        let mut raw = Vec::new();
        if reader.read_until(b'\n', &mut raw)? == 0 || raw == b"\r\n" || raw == b"\n" {
            break;
        }
        let line = String::from_utf8_lossy(&raw);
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

    /// The server as a client meets it: the status line and body of a raw request.
    fn ask(addr: std::net::SocketAddr, raw: &[u8]) -> (String, Vec<u8>) {
        let mut stream = TcpStream::connect(addr).unwrap();
        // The server may answer and close before reading all of a long request: the
        // rest of the write, or the read after the answer, then meets a reset.
        let _ = stream.write_all(raw);
        let mut out = Vec::new();
        let mut chunk = [0u8; 4096];
        while let Ok(n @ 1..) = stream.read(&mut chunk) {
            out.extend_from_slice(&chunk[..n]);
        }
        let end = out.windows(4).position(|w| w == b"\r\n\r\n").map_or(out.len(), |i| i + 4);
        let head = String::from_utf8_lossy(&out[..end]).into_owned();
        (head.lines().next().unwrap_or("").to_string(), out[end..].to_vec())
    }

    #[test]
    fn hostile_requests_get_4xx_and_the_server_keeps_serving() {
        let dir = std::env::temp_dir().join(format!("site-serve-net-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("en")).unwrap();
        std::fs::write(dir.join("index.html"), "<h1>index</h1>").unwrap();
        std::fs::write(dir.join("en/a.html"), "a").unwrap();
        std::fs::write(dir.parent().unwrap().join("secret.txt"), "secret").unwrap();
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let served = dir.clone();
        std::thread::spawn(move || serve_on(listener, &served));
        let get = |path: &str| ask(addr, format!("GET {path} HTTP/1.1\r\nHost: x\r\n\r\n").as_bytes());
        let mut cases = 0;
        for path in [
            "/../secret.txt",
            "/en/../../secret.txt",
            "/%2e%2e/secret.txt",
            "/%2E%2E%2Fsecret.txt",
            "/en%2fa.html",
            "/..%5csecret.txt",
            "//etc/passwd",
            "/en/a.html/..",
            &format!("/{}", "a".repeat(4000)),
        ] {
            let (status, body) = get(path);
            assert!(status.starts_with("HTTP/1.1 4"), "{path}: {status}");
            assert!(!String::from_utf8_lossy(&body).contains("secret"), "{path}");
            cases += 1;
        }
        let (status, _) = get(&format!("/{}", "a".repeat(20_000)));
        assert!(status.starts_with("HTTP/1.1 414"), "a 20 KB path: {status}");
        for method in ["POST", "PUT", "DELETE", "OPTIONS", "TRACE", "CONNECT", "BREW"] {
            let (status, _) = ask(addr, format!("{method} /index.html HTTP/1.1\r\n\r\n").as_bytes());
            assert!(status.starts_with("HTTP/1.1 405"), "{method}: {status}");
            cases += 1;
        }
        // Garbage, an empty request, a client that hangs up at once.
        assert!(ask(addr, b"\x00\xff\xfe garbage\r\n\r\n").0.starts_with("HTTP/1.1 4"));
        drop(TcpStream::connect(addr).unwrap());
        // 100 clients at once all get the page.
        let clients: Vec<_> = (0..100).map(|_| std::thread::spawn(move || get_index(addr))).collect();
        for client in clients {
            let (status, body) = client.join().unwrap();
            assert_eq!((status.as_str(), body.as_slice()), ("HTTP/1.1 200 OK", &b"<h1>index</h1>"[..]));
        }
        assert_eq!(get("/en/a.html").0, "HTTP/1.1 200 OK", "still serving");
        eprintln!("{cases} hostile requests refused, 100 parallel ones served");
    }

    fn get_index(addr: std::net::SocketAddr) -> (String, Vec<u8>) {
        ask(addr, b"GET /index.html HTTP/1.1\r\nHost: x\r\n\r\n")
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
