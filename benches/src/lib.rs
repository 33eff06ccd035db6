//! Helpers of cablebot's benchmarks: a tiny HTTP client, percentiles, and the server under test.

pub mod http;
pub mod server;
pub mod stats;
