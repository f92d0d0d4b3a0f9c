//! Targets `profeta:strategy@0.1.0`, the previous version, which this host no longer implements.
//! Written against raw wit-bindgen (not the SDK, which always targets the current version).

wit_bindgen::generate!({
    inline: "
        package profeta:strategy@0.1.0;

        interface log {
            enum level { debug, info, warn, error }
            write: func(level: level, message: string);
        }

        interface agent {
            load: func() -> u32;
        }

        world strategy {
            import log;
            export agent;
        }
    ",
});

struct FromTheFuture;

impl exports::profeta::strategy::agent::Guest for FromTheFuture {
    fn load() -> u32 {
        profeta::strategy::log::write(profeta::strategy::log::Level::Info, "hello from 0.1.0");
        0
    }
}

export!(FromTheFuture);
