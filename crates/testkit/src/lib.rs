//! Statistical test harness for mcrt's sampling routines and estimators.
//!
//! - [`sphere`]: chi-square goodness of fit of a direction sampler against its pdf, over an
//!   odd-sized grid in `(cos θ, φ)` with each cell's expected count integrated from the pdf;
//! - [`plane`]: the same for point samplers in the plane (area lights, disks, triangles);
//! - [`chi2`]: the statistic itself with pooling of low cells, p-values, and the Šidák
//!   correction for a family of tests ([`assert_chi2`]);
//! - [`stats`]: a Welford mean/variance accumulator and the z-test of a mean against an
//!   analytic value ([`assert_z`]);
//! - [`special`]: `ln Γ`, the regularized incomplete gamma functions, the chi-square tail;
//! - [`quad`]: the adaptive 2D quadrature behind the expected counts;
//! - [`rng`]: a small generator for tests that need one of their own.
//!
//! Every test built on this fixes its seeds, so it always passes or always fails; the
//! significance levels say how often a correct implementation would fail over random seeds.

pub mod chi2;
pub mod plane;
pub mod quad;
pub mod rng;
pub mod special;
pub mod sphere;
pub mod stats;

pub use chi2::{assert_chi2, chi2_counts, chi2_test, sidak_alpha, Cell, Chi2Result};
pub use plane::PlaneGrid;
pub use quad::{integrate_2d, integrate_2d_with_budget, Quadrature, MAX_EVALS};
pub use rng::SplitMix64;
pub use special::{chi2_sf, gamma_p, gamma_q, ln_gamma};
pub use sphere::{direction, SphereBin, SphereGrid};
pub use stats::{assert_z, z_score, z_sidak, MeanVar, ZTest};
