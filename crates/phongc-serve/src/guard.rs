//! Who may talk to the server. Listening on loopback is not enough: any web page the user
//! visits can send requests to 127.0.0.1, and one that re-points its own name there (DNS
//! rebinding) is even same-origin with the server. So every request must be addressed to
//! the server by a loopback name and its own port (`Host`), every write must come from the
//! server's own page (`Origin`), and the API must be given the secret the run printed,
//! which no other page can know.

use axum::extract::{Request, State};
use axum::http::{HeaderMap, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

/// The header that carries the run's secret to the API.
pub const TOKEN_HEADER: &str = "x-phongc-token";

/// A per-run secret: 128 random bits, as 32 hexadecimal digits.
#[derive(Clone, PartialEq, Eq)]
pub struct Token(String);

impl Token {
    /// A new random secret, from the operating system's generator.
    pub fn random() -> std::io::Result<Token> {
        let mut bits = [0u8; 16];
        getrandom::fill(&mut bits).map_err(std::io::Error::other)?;
        Ok(Token(bits.iter().map(|b| format!("{b:02x}")).collect()))
    }

    /// The secret as the page's URL and the header carry it.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Whether `given` is this secret, in time that does not depend on where they differ.
    fn matches(&self, given: &[u8]) -> bool {
        let expected = self.0.as_bytes();
        given.len() == expected.len()
            && given
                .iter()
                .zip(expected)
                .fold(0u8, |differ, (a, b)| differ | (a ^ b))
                == 0
    }
}

impl std::fmt::Debug for Token {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Token(…)")
    }
}

/// What a request must show to be served: the port the server listens on (the only one
/// its `Host` and `Origin` may name) and the run's secret, where one is required.
#[derive(Clone, Debug)]
pub struct Access {
    /// The port the server is bound to.
    pub port: u16,
    /// The secret the API requires; `None` (`--no-token`): the API is open to any
    /// process on this machine that sends a loopback `Host`.
    pub token: Option<Token>,
}

/// Why a request was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Refused {
    /// No `Host`, or one that is not a loopback name with the server's port.
    Host,
    /// A write whose `Origin` is not the server's own page.
    Origin,
    /// An API request without the run's secret.
    MissingToken,
    /// An API request with another secret.
    WrongToken,
}

impl Refused {
    fn message(self, port: u16) -> String {
        match self {
            Refused::Host => format!(
                "this server answers only requests addressed to 127.0.0.1:{port}, \
                 localhost:{port} or [::1]:{port} (a page elsewhere cannot reach it by \
                 another name)"
            ),
            Refused::Origin => format!(
                "a change may only come from the page this server serves \
                 (http://127.0.0.1:{port}/), not from another site"
            ),
            Refused::MissingToken => format!(
                "the API needs the secret `phongc serve` printed: open the address it \
                 printed (http://127.0.0.1:{port}/?token=…), or send the `{TOKEN_HEADER}` \
                 header; `--no-token` turns this off"
            ),
            Refused::WrongToken => "the secret sent is not this server's: open the address \
                                    `phongc serve` printed for this run"
                .to_string(),
        }
    }

    fn code(self) -> &'static str {
        match self {
            Refused::Host => "host",
            Refused::Origin => "origin",
            Refused::MissingToken => "token_missing",
            Refused::WrongToken => "token_wrong",
        }
    }
}

impl Access {
    /// Whether `authority` (a `Host` header's value) is this server by a loopback name.
    fn is_own_authority(&self, authority: &str) -> bool {
        let (host, port) = match authority.rsplit_once(':') {
            // `[::1]` has colons of its own; a port follows the bracket.
            Some((host, port)) if !port.contains(']') => (host, Some(port)),
            _ => (authority, None),
        };
        let port_matches = match port {
            Some(port) => port.parse::<u16>() == Ok(self.port),
            // A browser leaves out the scheme's default port.
            None => self.port == 80,
        };
        port_matches
            && (host == "127.0.0.1" || host.eq_ignore_ascii_case("localhost") || host == "[::1]")
    }

    /// Whether `origin` (an `Origin` header's value) is the server's own page.
    fn is_own_origin(&self, origin: &str) -> bool {
        origin
            .strip_prefix("http://")
            .is_some_and(|authority| self.is_own_authority(authority))
    }

    /// Why a request with this method, path and headers may not be served, if it may not.
    fn refusal(&self, method: &Method, path: &str, headers: &HeaderMap) -> Option<Refused> {
        let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
        if !host.is_some_and(|h| self.is_own_authority(h)) {
            return Some(Refused::Host);
        }
        let changes = !matches!(*method, Method::GET | Method::HEAD | Method::OPTIONS);
        if changes
            && let Some(origin) = headers.get(header::ORIGIN)
            && !origin.to_str().is_ok_and(|o| self.is_own_origin(o))
        {
            return Some(Refused::Origin);
        }
        if let Some(token) = &self.token
            && path.starts_with("/api/")
        {
            return match headers.get(TOKEN_HEADER) {
                None => Some(Refused::MissingToken),
                Some(given) if !token.matches(given.as_bytes()) => Some(Refused::WrongToken),
                Some(_) => None,
            };
        }
        None
    }
}

/// The middleware that refuses, with a 403 and a message, every request [`Access`] does
/// not allow, before its body is read.
pub async fn guard(State(access): State<Access>, request: Request, next: Next) -> Response {
    match access.refusal(request.method(), request.uri().path(), request.headers()) {
        None => next.run(request).await,
        Some(refused) => (
            StatusCode::FORBIDDEN,
            axum::Json(serde_json::json!({
                "error": refused.message(access.port),
                "refused": refused.code(),
            })),
        )
            .into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn access() -> Access {
        Access {
            port: 8932,
            token: Some(Token("0123456789abcdef0123456789abcdef".into())),
        }
    }

    fn headers(pairs: &[(&'static str, &str)]) -> HeaderMap {
        let mut map = HeaderMap::new();
        for (name, value) in pairs {
            map.insert(*name, value.parse().unwrap());
        }
        map
    }

    #[test]
    fn only_loopback_names_with_the_servers_port_are_its_own() {
        let a = access();
        for own in [
            "127.0.0.1:8932",
            "localhost:8932",
            "LocalHost:8932",
            "[::1]:8932",
        ] {
            assert!(a.is_own_authority(own), "{own}");
        }
        for foreign in [
            "evil.example:8932",
            "127.0.0.1:8933",
            "127.0.0.1",
            "localhost",
            "127.0.0.1.evil.example:8932",
            "localhost.:8932",
            "[::1]",
            "[::2]:8932",
            "0.0.0.0:8932",
            "127.0.0.2:8932",
            "127.0.0.1:08932x",
            "",
        ] {
            assert!(!a.is_own_authority(foreign), "{foreign}");
        }
    }

    #[test]
    fn writes_from_another_origin_and_api_calls_without_the_secret_are_refused() {
        let a = access();
        let own = ("host", "127.0.0.1:8932");
        let secret = (TOKEN_HEADER, "0123456789abcdef0123456789abcdef");
        let put = Method::PUT;
        let path = "/api/file";
        assert_eq!(a.refusal(&put, path, &headers(&[own, secret])), None);
        assert_eq!(
            a.refusal(
                &put,
                path,
                &headers(&[own, secret, ("origin", "http://127.0.0.1:8932")])
            ),
            None
        );
        for origin in [
            "http://evil.example",
            "null",
            "https://127.0.0.1:8932",
            "http://127.0.0.1:8933",
        ] {
            assert_eq!(
                a.refusal(&put, path, &headers(&[own, secret, ("origin", origin)])),
                Some(Refused::Origin),
                "{origin}"
            );
        }
        // A read from another origin is not a change (the browser keeps its answer from
        // the other page), so only Host and the secret decide it.
        assert_eq!(
            a.refusal(
                &Method::GET,
                path,
                &headers(&[own, secret, ("origin", "http://evil.example")])
            ),
            None
        );
        assert_eq!(
            a.refusal(&put, path, &headers(&[own])),
            Some(Refused::MissingToken)
        );
        assert_eq!(
            a.refusal(
                &put,
                path,
                &headers(&[own, (TOKEN_HEADER, "0123456789abcdef0123456789abcdeF")])
            ),
            Some(Refused::WrongToken)
        );
        // The page's own files carry no secret; the Host rule still holds for them.
        assert_eq!(a.refusal(&Method::GET, "/app.js", &headers(&[own])), None);
        assert_eq!(
            a.refusal(
                &Method::GET,
                "/",
                &headers(&[("host", "evil.example:8932")])
            ),
            Some(Refused::Host)
        );
        assert_eq!(
            a.refusal(&Method::GET, "/", &HeaderMap::new()),
            Some(Refused::Host)
        );
        let open = Access {
            token: None,
            ..access()
        };
        assert_eq!(open.refusal(&put, path, &headers(&[own])), None);
    }
}
