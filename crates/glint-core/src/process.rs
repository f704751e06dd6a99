//! What the operating system says about this process: its resident memory,
//! for the memory regression tests and the inspector's long-run figures.

/// The resident set size in bytes (`VmRSS` of `/proc/self/status`); `None`
/// where the OS has no such file (not Linux).
pub fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}
