//! An engine in another process, in any language, reached through the engine protocol
//! (docs/engine-protocol.md): [`protocol`] is the wire, [`adapter`] the child process janus talks
//! to, [`rig`] the rig contract over them (an `EngineRig` whose calls are messages).

pub mod adapter;
pub mod protocol;
pub mod rig;
