//! Memory figures at the bottom of the crate: how much memory the process may still take
//! (the system's `MemAvailable`, capped by a cgroup v2 limit when there is one) and byte
//! counts written for people. Loading refuses a mesh that would not fit before reading it.

/// Bytes the process may still allocate: the smaller of `/proc/meminfo`'s `MemAvailable`
/// and the room left under `/sys/fs/cgroup/memory.max`; `None` where neither can be read.
pub fn available_memory() -> Option<u64> {
    fn meminfo() -> Option<u64> {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        let rest = text.lines().find_map(|l| l.strip_prefix("MemAvailable:"))?;
        let kib: u64 = rest.trim().trim_end_matches("kB").trim().parse().ok()?;
        Some(kib.saturating_mul(1024))
    }
    fn cgroup_room() -> Option<u64> {
        let read = |name: &str| std::fs::read_to_string(format!("/sys/fs/cgroup/{name}")).ok()?.trim().parse::<u64>().ok();
        Some(read("memory.max")?.saturating_sub(read("memory.current")?))
    }
    [meminfo(), cgroup_room()].into_iter().flatten().min()
}

/// A byte count for messages in powers of 1000: `512 bytes`, `3.4 MB`, `21.0 GB`.
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [(f64, &str); 3] = [(1e9, "GB"), (1e6, "MB"), (1e3, "kB")];
    let b = bytes as f64;
    match UNITS.iter().find(|(scale, _)| b >= *scale) {
        Some((scale, unit)) => format!("{:.1} {unit}", b / scale),
        None => format!("{bytes} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_are_written_in_powers_of_1000() {
        assert_eq!(human_bytes(0), "0 bytes");
        assert_eq!(human_bytes(999), "999 bytes");
        assert_eq!(human_bytes(1000), "1.0 kB");
        assert_eq!(human_bytes(3_400_000), "3.4 MB");
        assert_eq!(human_bytes(21_000_000_000), "21.0 GB");
    }

    #[test]
    fn available_memory_is_positive_where_it_can_be_read() {
        if let Some(m) = available_memory() {
            assert!(m > 0);
        }
    }
}
