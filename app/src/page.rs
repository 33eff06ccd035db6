//! Which page an address shows. A plain `match` instead of a router: the router erases each page's
//! view, which compiles every page once more into the browser bundle.

/// The pages of the app, and the answer for any other address.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Page {
    Control,
    Setup,
    Calibration,
    /// The phone laid on the platform streams its motion sensors from here (not in the navigation: a phone
    /// opens it from Control's link or QR code).
    Platform,
    NotFound,
}

impl Page {
    /// The page an address shows (`/setup/` is `/setup`).
    pub fn from_path(path: &str) -> Page {
        match path.trim_end_matches('/') {
            "" => Page::Control,
            "/setup" => Page::Setup,
            "/calibration" => Page::Calibration,
            "/platform" => Page::Platform,
            _ => Page::NotFound,
        }
    }

    /// The page of the request being rendered (server) or of the address bar (browser).
    pub fn current() -> Page {
        #[cfg(feature = "ssr")]
        {
            let parts = leptos::prelude::use_context::<http::request::Parts>();
            Page::from_path(parts.as_ref().map_or("/", |parts| parts.uri.path()))
        }
        #[cfg(all(feature = "hydrate", not(feature = "ssr")))]
        {
            let path = web_sys::window().and_then(|window| window.location().pathname().ok());
            Page::from_path(path.as_deref().unwrap_or("/"))
        }
        #[cfg(not(any(feature = "ssr", feature = "hydrate")))]
        Page::Control
    }
}

#[cfg(test)]
mod tests {
    use super::Page;

    #[test]
    fn each_address_shows_its_page() {
        assert_eq!(Page::from_path("/"), Page::Control);
        assert_eq!(Page::from_path(""), Page::Control);
        assert_eq!(Page::from_path("/setup"), Page::Setup);
        assert_eq!(Page::from_path("/setup/"), Page::Setup);
        assert_eq!(Page::from_path("/calibration"), Page::Calibration);
        assert_eq!(Page::from_path("/platform"), Page::Platform);
        assert_eq!(Page::from_path("/setupx"), Page::NotFound);
        assert_eq!(Page::from_path("/setup/more"), Page::NotFound);
        assert_eq!(Page::from_path("/favicon.ico"), Page::NotFound);
    }
}
