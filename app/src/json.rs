//! Reading the API's JSON. In the browser the text goes through the browser's own `JSON.parse` and is then mapped
//! onto the wire types (serde-wasm-bindgen): serde_json's parser, compiled once per type, was a tenth of the bundle.

use serde::de::DeserializeOwned;

/// The value a JSON text describes, or why it is not one.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<T, String> {
    #[cfg(feature = "hydrate")]
    {
        let value = js_sys::JSON::parse(text).map_err(|_| "the answer is not JSON".to_string())?;
        serde_wasm_bindgen::from_value(value).map_err(|error| error.to_string())
    }
    #[cfg(not(feature = "hydrate"))]
    {
        serde_json::from_str(text).map_err(|error| error.to_string())
    }
}
