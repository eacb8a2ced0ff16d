//! Bounded work. Checking, drawing and judging take CPU and memory (a 1024² reference
//! image is about 150 MB while it is made), so at most one request per core runs at once,
//! a few more wait their turn, and past that a request is answered at once with a 503 and
//! `Retry-After`, before its body is read. Work a page has superseded (an edit typed
//! before the last one was drawn) is dropped when its turn comes instead of being done.

use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// The header in which a page names itself (any short string it chose at random).
pub const PAGE_HEADER: &str = "x-phongc-page";
/// The header in which a page numbers its requests: a larger number supersedes a
/// smaller one from the same page.
pub const SEQUENCE_HEADER: &str = "x-phongc-seq";

/// The seconds a refused request is told to wait (`Retry-After`).
pub const RETRY_AFTER_SECONDS: u32 = 1;

/// The most pages whose latest request is remembered; past it the oldest are forgotten
/// (their stale work is then done rather than dropped, which costs time, not safety).
const REMEMBERED_PAGES: usize = 256;

/// How much work runs at once and how much may wait.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capacity {
    /// Requests that run at once.
    pub running: usize,
    /// Requests that may wait behind them.
    pub waiting: usize,
}

impl Capacity {
    /// One running request per core, and four per core waiting: a page has at most one
    /// request in flight (it checks, then draws, then judges), so this serves several
    /// pages without a refusal while keeping memory to `running` images.
    pub fn of_this_machine() -> Capacity {
        let cores = std::thread::available_parallelism().map_or(1, usize::from);
        Capacity {
            running: cores,
            waiting: 4 * cores,
        }
    }
}

/// The server's work: who runs, how many wait, and each page's latest request.
#[derive(Clone)]
pub struct Work {
    capacity: Capacity,
    running: Arc<Semaphore>,
    admitted: Arc<AtomicUsize>,
    latest: Arc<Mutex<HashMap<String, u64>>>,
}

/// A request let in: it holds a place (running or waiting) until it is dropped.
pub struct Ticket {
    admitted: Arc<AtomicUsize>,
    page: Option<(String, u64)>,
}

impl Drop for Ticket {
    fn drop(&mut self) {
        self.admitted.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Why work was not done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turned {
    /// Every place, running and waiting, is taken.
    Busy,
    /// The page sent a later request before this one's turn came.
    Superseded,
}

impl IntoResponse for Turned {
    fn into_response(self) -> Response {
        match self {
            Turned::Busy => {
                let mut response = (
                    StatusCode::SERVICE_UNAVAILABLE,
                    axum::Json(serde_json::json!({
                        "error": "the server is busy drawing for other requests; try again",
                        "busy": true,
                    })),
                )
                    .into_response();
                response
                    .headers_mut()
                    .insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_SECONDS));
                response
            }
            Turned::Superseded => (
                StatusCode::CONFLICT,
                axum::Json(serde_json::json!({
                    "error": "superseded by a later request from this page",
                    "superseded": true,
                })),
            )
                .into_response(),
        }
    }
}

impl Work {
    /// Work bounded by `capacity`.
    pub fn new(capacity: Capacity) -> Work {
        Work {
            capacity,
            running: Arc::new(Semaphore::new(capacity.running.max(1))),
            admitted: Arc::new(AtomicUsize::new(0)),
            latest: Arc::new(Mutex::new(HashMap::new())),
        }
    }

    /// A place for a request with `headers`, or [`Turned::Busy`] when there is none. A
    /// request that names its page and number makes every earlier one of that page stale.
    pub fn admit(&self, headers: &HeaderMap) -> Result<Ticket, Turned> {
        let places = self.capacity.running.max(1) + self.capacity.waiting;
        let taken = self.admitted.fetch_add(1, Ordering::AcqRel);
        let ticket = Ticket {
            admitted: self.admitted.clone(),
            page: page_and_sequence(headers),
        };
        if taken >= places {
            return Err(Turned::Busy);
        }
        if let Some((page, sequence)) = &ticket.page {
            let mut latest = self.latest.lock().unwrap_or_else(|p| p.into_inner());
            if latest.len() >= REMEMBERED_PAGES && !latest.contains_key(page) {
                latest.clear();
            }
            let newest = latest.entry(page.clone()).or_insert(*sequence);
            *newest = (*newest).max(*sequence);
        }
        Ok(ticket)
    }

    fn is_stale(&self, ticket: &Ticket) -> bool {
        let Some((page, sequence)) = &ticket.page else {
            return false;
        };
        let latest = self.latest.lock().unwrap_or_else(|p| p.into_inner());
        latest.get(page).is_some_and(|newest| newest > sequence)
    }

    /// Waits for `ticket`'s turn, then runs `work` on a blocking thread. The turn and
    /// the place are held until `work` ends, even if the client has gone, so no more
    /// than [`Capacity::running`] run at once.
    pub async fn run<T: Send + 'static, E: Send + 'static>(
        &self,
        ticket: Ticket,
        work: impl FnOnce() -> Result<T, E> + Send + 'static,
    ) -> Result<Result<T, E>, Turned> {
        let permit: OwnedSemaphorePermit = self
            .running
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| Turned::Busy)?;
        if self.is_stale(&ticket) {
            return Err(Turned::Superseded);
        }
        let done = tokio::task::spawn_blocking(move || {
            let _turn = (permit, ticket);
            work()
        })
        .await;
        // A panic in `work` is a bug; the server goes on, and this request is refused.
        done.map_err(|_| Turned::Busy)
    }
}

fn page_and_sequence(headers: &HeaderMap) -> Option<(String, u64)> {
    let page = headers.get(PAGE_HEADER)?.to_str().ok()?;
    let sequence = headers.get(SEQUENCE_HEADER)?.to_str().ok()?.parse().ok()?;
    (!page.is_empty() && page.len() <= 64).then(|| (page.to_string(), sequence))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_page(page: &str, sequence: u64) -> HeaderMap {
        let mut headers = HeaderMap::new();
        headers.insert(PAGE_HEADER, page.parse().unwrap());
        headers.insert(SEQUENCE_HEADER, sequence.into());
        headers
    }

    #[test]
    fn past_the_places_requests_are_turned_away_and_a_place_comes_back_when_dropped() {
        let work = Work::new(Capacity {
            running: 2,
            waiting: 3,
        });
        let held: Vec<_> = (0..5)
            .map(|_| work.admit(&HeaderMap::new()).expect("a place"))
            .collect();
        assert_eq!(work.admit(&HeaderMap::new()).err(), Some(Turned::Busy));
        drop(held);
        assert!(work.admit(&HeaderMap::new()).is_ok());
        assert_eq!(work.admitted.load(Ordering::Acquire), 0);
    }

    #[test]
    fn a_later_request_of_the_same_page_makes_earlier_ones_stale() {
        let work = Work::new(Capacity::of_this_machine());
        let first = work.admit(&from_page("a", 1)).unwrap();
        let other = work.admit(&from_page("b", 1)).unwrap();
        assert!(!work.is_stale(&first));
        let second = work.admit(&from_page("a", 2)).unwrap();
        assert!(work.is_stale(&first));
        assert!(!work.is_stale(&second));
        assert!(!work.is_stale(&other));
        // Numbers that come out of order do not make the newest stale.
        let late = work.admit(&from_page("a", 1)).unwrap();
        assert!(work.is_stale(&late) && !work.is_stale(&second));
    }
}
