//! The integration tests, one binary: each module is one subject.

mod aov_cli;
mod bad_input;
mod bad_samples;
mod checkpoint;
mod common;
mod compare_merge;
mod converge;
mod faults;
mod filters_cli;
mod integrate_cli;
mod limits;
mod mitsuba_xml;
mod parts;
mod scenes_cli;
mod study;
mod tutorial;
