//! An engine in another process, in any language, reached through the engine protocol
//! (docs/engine-protocol.md): [`protocol`] is the wire, [`adapter`] the child process janus talks
//! to. The rig contract over it (an `EngineRig` whose calls are messages) builds on these.

pub mod adapter;
pub mod protocol;
