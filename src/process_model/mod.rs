//! An engine in another process, in any language, reached through the engine protocol
//! (docs/engine-protocol.md): [`protocol`] is the wire, [`adapter`] the child process janus talks
//! to, [`rig`] the rig contract over them (an `EngineRig` whose calls are messages), [`registry`]
//! the engines janus knows how to start.

pub mod adapter;
pub mod protocol;
pub mod registry;
pub mod rig;
