//! The integration tests, one binary: each module is one subject.

mod analytic_lights;
mod aov;
mod bsdf_models;
mod bsdfs;
mod builtin_scenes;
mod bvh;
mod cameras;
mod common;
mod cornell_agreement;
mod filters;
mod furnace;
mod fuzz_regressions;
mod instancing;
mod lights;
mod mc_lab;
mod mesh_ply;
mod mesh_serialized;
mod mesh_shapes;
mod mis_one_vs_multi;
mod mitsuba_reference;
mod mitsuba_scenes;
mod render_determinism;
mod samplers;
mod scene_proptest;
mod textures;
mod warps;
