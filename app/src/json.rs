//! Reading the API's JSON. In the browser the text goes through the browser's own `JSON.parse`, becomes one
//! `serde_json::Value` (serde-wasm-bindgen), and every wire type is read from that value: one decoder for all
//! of them, the same one the tagged enums read their variants with (`cablebot_shared::tagged`), so no type's
//! `Deserialize` is compiled twice. serde_json's text parser, compiled once per type, was a tenth of the bundle
//! (parsing the text into the value with it instead of `JSON.parse` measured 0.9 KB larger, brotli).

use serde::de::DeserializeOwned;

/// The value a JSON text describes, or why it is not one.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<T, String> {
    #[cfg(feature = "hydrate")]
    {
        let value = js_sys::JSON::parse(text).map_err(|_| "the answer is not JSON".to_string())?;
        let value: serde_json::Value = serde_wasm_bindgen::from_value(value).map_err(|error| error.to_string())?;
        T::deserialize(value).map_err(|error| error.to_string())
    }
    #[cfg(not(feature = "hydrate"))]
    {
        serde_json::from_str(text).map_err(|error| error.to_string())
    }
}
