//! The web explorer (wasm32 only): the page's UI and the worker's request handling.
//!
//! Data flow: a control changes → [`app`] validates it, writes the URL hash
//! ([`crate::ui::url_state`]) and posts a [`crate::protocol::Request`] through [`worker_client`] → the
//! worker ([`worker`]) coalesces queued requests, solves the newest and posts a
//! [`crate::protocol::Response`] (bulk data as transferred `Float64Array`s, [`wire`]) → the page
//! draws the four [`charts`] and the [`readout`]. The UI thread never integrates. Where the
//! browser can, the live charts are drawn by a worker of their own on `OffscreenCanvas`es
//! ([`painter`], [`painter_client`]): the page's main thread then neither rasterises nor
//! commits them.

pub mod app;
pub mod basins_view;
pub mod branch_view;
pub mod charts;
pub mod classroom_view;
pub mod design;
pub mod dom;
pub mod export;
pub mod heap;
pub mod live_view;
pub mod map_view;
pub mod mesh;
pub mod painter;
pub mod painter_client;
pub mod panic;
pub mod pool;
pub mod readout;
pub mod stiffness_view;
pub mod stories_view;
pub mod study_view;
pub mod sweep_view;
pub mod wire;
pub mod worker;
pub mod worker_client;
