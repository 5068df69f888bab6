//! `rig-check elf-size --elf FILE`: flash and static RAM of the firmware image from its ELF
//! section headers, without binutils' `size` (which this machine may lack).
//!
//! Flash: every allocated section with contents (vector table, code, read-only data, and the
//! initial values of .data, which the start-up code copies to RAM). Static RAM: every
//! allocated, writable section (.data, .bss, .uninit). The stack is not a section; the image
//! measures its high-water mark itself (`STACK` line).

use std::fs;
use std::path::Path;

use anyhow::{bail, Context, Result};

const SHF_WRITE: u32 = 0x1;
const SHF_ALLOC: u32 = 0x2;
const SHT_NOBITS: u32 = 8;

/// One section.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Section {
    /// Name.
    pub name: String,
    /// sh_type.
    pub kind: u32,
    /// sh_flags.
    pub flags: u32,
    /// Size, bytes.
    pub size: u32,
}

fn u16_at(b: &[u8], at: usize) -> Result<u16> {
    Ok(u16::from_le_bytes(
        b.get(at..at + 2).context("truncated ELF")?.try_into()?,
    ))
}

fn u32_at(b: &[u8], at: usize) -> Result<u32> {
    Ok(u32::from_le_bytes(
        b.get(at..at + 4).context("truncated ELF")?.try_into()?,
    ))
}

/// The sections of a 32-bit little-endian ELF file.
pub fn sections(b: &[u8]) -> Result<Vec<Section>> {
    if b.get(0..4) != Some(b"\x7fELF") || b.get(4) != Some(&1) || b.get(5) != Some(&1) {
        bail!("not a 32-bit little-endian ELF file");
    }
    let shoff = u32_at(b, 0x20)? as usize;
    let shentsize = u16_at(b, 0x2E)? as usize;
    let shnum = u16_at(b, 0x30)? as usize;
    let shstrndx = u16_at(b, 0x32)? as usize;
    let header = |i: usize| shoff + i * shentsize;
    let strtab = u32_at(b, header(shstrndx) + 0x10)? as usize;
    let mut out = Vec::with_capacity(shnum);
    for i in 0..shnum {
        let h = header(i);
        let name_off = strtab + u32_at(b, h)? as usize;
        let end = b[name_off..]
            .iter()
            .position(|&c| c == 0)
            .context("unterminated section name")?;
        out.push(Section {
            name: String::from_utf8_lossy(&b[name_off..name_off + end]).into_owned(),
            kind: u32_at(b, h + 0x04)?,
            flags: u32_at(b, h + 0x08)?,
            size: u32_at(b, h + 0x14)?,
        });
    }
    Ok(out)
}

/// (flash, static RAM) in bytes.
pub fn footprint(sections: &[Section]) -> (u64, u64) {
    let alloc = sections.iter().filter(|s| s.flags & SHF_ALLOC != 0);
    let flash = alloc
        .clone()
        .filter(|s| s.kind != SHT_NOBITS)
        .map(|s| u64::from(s.size))
        .sum();
    let ram = alloc
        .filter(|s| s.flags & SHF_WRITE != 0 || s.name == ".data")
        .map(|s| u64::from(s.size))
        .sum();
    (flash, ram)
}

/// Prints the footprint and the sections behind it.
pub fn run(path: &Path) -> Result<()> {
    let bytes = fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let secs = sections(&bytes)?;
    let (flash, ram) = footprint(&secs);
    for s in secs
        .iter()
        .filter(|s| s.flags & SHF_ALLOC != 0 && s.size > 0)
    {
        println!("  section {:<16} {:>9} bytes", s.name, s.size);
    }
    println!("FOOTPRINT flash={flash} ram_static={ram}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_counts_data_in_both() {
        let s = |name: &str, kind, flags, size| Section {
            name: name.into(),
            kind,
            flags,
            size,
        };
        let secs = [
            s(".text", 1, SHF_ALLOC | 0x4, 1000),
            s(".rodata", 1, SHF_ALLOC, 200),
            s(".data", 1, SHF_ALLOC | SHF_WRITE, 16),
            s(".bss", SHT_NOBITS, SHF_ALLOC | SHF_WRITE, 64),
            s(".debug_info", 1, 0, 5000),
        ];
        assert_eq!(footprint(&secs), (1216, 80));
        assert!(sections(b"not an elf").is_err());
    }
}
