//! Running cases: the solver at the capacity a case needs ([`crate::sizes`]), the
//! one time loop ([`time_loop`]), what is tracked during a run
//! ([`tracker`]), the plate's record ([`plate`]), the runs with their outputs ([`job`]) and without
//! ([`validation`]), the worker pool ([`pool`]) and the timing runs
//! ([`mod@bench`]).

pub mod bench;
pub mod health;
pub mod job;
pub mod pipeline;
pub mod plate;
pub mod pool;
pub mod time_loop;
pub mod tracker;
pub mod validation;
pub mod wedge;
