//! `mcrt info SCENE`: what a scene holds, without rendering it: film, camera, sampler and
//! integrator, shapes by kind, triangles and the memory of meshes and BVH, materials, lights
//! by kind, the bounding box, the time the scene took to load and the files read.

use crate::args::{self, XmlArgs};
use anyhow::Result;
use clap::Args;
use mcrt::accel::PrimRef;
use mcrt::camera::Camera;
use mcrt::geometry::Prim;
use mcrt::light::Light;
use mcrt::memory::human_bytes;
use std::collections::BTreeMap;

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The scene: a Mitsuba .xml file, a .toml file or a built-in name.
    pub scene: String,
    #[command(flatten)]
    pub xml: XmlArgs,
}

pub fn run(a: InfoArgs) -> Result<()> {
    let start = std::time::Instant::now();
    let scene = args::open_scene(&a.scene, None, &a.xml)?;
    let loaded = start.elapsed().as_secs_f64();
    let spec = args::resolve_spec(&scene, None)?;
    let integrator = mcrt::integrator::Integrator::from_spec(&spec)?;
    println!("scene       {}", scene.name);
    println!("film        {} x {}", scene.width, scene.height);
    match scene.adaptive {
        Some(p) => println!("sampler     {} at {} spp, adaptive after a {p}-spp pilot", mcrt::names::Named::name(scene.sampler), scene.spp),
        None => println!("sampler     {} at {} spp", mcrt::names::Named::name(scene.sampler), scene.spp),
    }
    let kind = match &scene.camera {
        Camera::Perspective(_) => "perspective",
        Camera::ThinLens(_) => "thinlens",
        Camera::Orthographic(_) => "orthographic",
    };
    let f = scene.camera.forward();
    println!("camera      {kind} looking along [{:.4}, {:.4}, {:.4}]", f.x, f.y, f.z);
    println!("integrator  {}", integrator.canonical());
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for p in scene.accel.primitives() {
        let k = match p {
            PrimRef::Triangle(_) | PrimRef::Other(Prim::Triangle(_)) => "triangles",
            PrimRef::Other(Prim::Sphere(_)) => "spheres",
            PrimRef::Other(Prim::Planar(_)) => "planar",
            PrimRef::Other(Prim::Cylinder(_)) => "cylinders",
        };
        *kinds.entry(k).or_default() += 1;
    }
    let prims: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    println!("shapes      {} ({})", scene.shapes.len(), if prims.is_empty() { "empty".to_string() } else { prims.join(", ") });
    let mesh_bytes: usize = scene.meshes.iter().map(|m| m.bytes()).sum();
    let tris: usize = scene.meshes.iter().map(|m| m.indices.len()).sum();
    println!("meshes      {} with {} triangles, {}", scene.meshes.len(), tris, human_bytes(mesh_bytes as u64));
    let st = scene.accel.stats();
    println!(
        "bvh         {} nodes, {} leaves, depth {}, {} ({} nodes + {} triangle packets + {} other primitives)",
        st.nodes,
        st.leaves,
        st.max_depth,
        human_bytes((st.node_bytes + st.packet_bytes + st.prim_bytes) as u64),
        human_bytes(st.node_bytes as u64),
        human_bytes(st.packet_bytes as u64),
        human_bytes(st.prim_bytes as u64)
    );
    match &scene.instances {
        None => println!("instances   0"),
        Some(top) => {
            // each group's BVH once, however many instances share it
            let mut groups: BTreeMap<u32, usize> = BTreeMap::new();
            let mut n = 0usize;
            for p in top.primitives() {
                if let PrimRef::Other(i) = p {
                    n += 1;
                    let s = i.blas.stats();
                    groups.insert(i.group, s.node_bytes + s.packet_bytes + s.prim_bytes);
                }
            }
            let st = top.stats();
            println!(
                "instances   {n} of {} groups, {} (group BVHs {} + top level {})",
                groups.len(),
                human_bytes((groups.values().sum::<usize>() + st.node_bytes + st.prim_bytes) as u64),
                human_bytes(groups.values().sum::<usize>() as u64),
                human_bytes((st.node_bytes + st.prim_bytes) as u64)
            );
        }
    }
    // images shared by several textures counted once
    let mut images: Vec<*const mcrt::texture::Texels> = Vec::new();
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    let mut image_bytes = 0usize;
    // the materials' textures and the lights'
    let of_lights = scene.lights.iter().filter_map(|l| match l {
        mcrt::light::Light::Area(a) => a.texture.as_ref().map(|t| &t.texture),
        mcrt::light::Light::Spot(s) => s.texture.as_ref(),
        mcrt::light::Light::Projector(p) => Some(&p.irradiance),
        _ => None,
    });
    for t in scene.materials.iter().flat_map(|m| m.textures.iter().map(|(_, t)| t)).chain(of_lights) {
        *kinds.entry(t.kind()).or_default() += 1;
        if let mcrt::texture::Texture::Bitmap(b) = t {
            let p = std::sync::Arc::as_ptr(&b.texels);
            if !images.contains(&p) {
                images.push(p);
                image_bytes += b.texels.bytes();
            }
        }
    }
    let ts: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let n: usize = kinds.values().sum();
    if n == 0 {
        println!("textures    0");
    } else {
        println!("textures    {n} ({}), {} images decoded, {}", ts.join(", "), images.len(), human_bytes(image_bytes as u64));
    }
    println!("materials   {}", scene.materials.len());
    let mut lights: BTreeMap<&str, usize> = BTreeMap::new();
    for l in &scene.lights {
        let k = match l {
            Light::Area(_) => "area",
            Light::Point(_) => "point",
            Light::Spot(_) => "spot",
            Light::Projector(_) => "projector",
            Light::Directional(_) => "directional",
            Light::Background(_) => "constant background",
            Light::EnvMap(_) => "envmap",
        };
        *lights.entry(k).or_default() += 1;
    }
    let ls: Vec<String> = lights.iter().map(|(k, n)| format!("{n} {k}")).collect();
    println!("lights      {}", if ls.is_empty() { "none".to_string() } else { ls.join(", ") });
    // an environment map's image is not a texture: its own line
    for l in &scene.lights {
        if let Light::EnvMap(e) = l {
            let (w, h) = e.resolution();
            println!("envmap      {w} x {h}, {}", human_bytes(e.texel_bytes() as u64));
        }
    }
    let b = &scene.bounds;
    if b.is_empty() {
        println!("bounds      empty");
    } else {
        println!("bounds      [{:.4}, {:.4}, {:.4}] to [{:.4}, {:.4}, {:.4}]", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
    }
    println!("loaded      {loaded:.3} s (files read, meshes and images decoded, BVH built)");
    for f in &scene.files {
        println!("file        {}", f.display());
    }
    Ok(())
}
