//! selvedge in the browser (wasm32 only).
