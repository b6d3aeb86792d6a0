//! Golden regression digests (to be filled).
#![no_std]
