//! The FMI 3.0 platform folders of `binaries/` (standard 3.0, section 2.5.1.1:
//! `<arch>-<sys>`, e.g. `x86_64-linux`), read from the built library's own
//! header (ELF, PE or Mach-O machine field), so that a library cross-built
//! for another target lands in that target's folder.

/// An FMI 3.0 platform tuple and the library's file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    pub arch: &'static str,
    pub system: &'static str,
}

impl Platform {
    /// The folder under `binaries/`.
    pub fn folder(self) -> String {
        format!("{}-{}", self.arch, self.system)
    }

    pub fn extension(self) -> &'static str {
        match self.system {
            "windows" => "dll",
            "darwin" => "dylib",
            _ => "so",
        }
    }

    /// The platform a shared library was built for, from its header.
    pub fn of_library(bytes: &[u8]) -> Result<Platform, String> {
        let at = |i: usize, n: usize| bytes.get(i..i + n);
        let u16_le = |i: usize| at(i, 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
        let u32_le = |i: usize| at(i, 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        let (system, arch) = if at(0, 4) == Some(b"\x7fELF") {
            // e_machine, little endian on every FMI 3.0 platform.
            let arch = match u16_le(18) {
                Some(0x3e) => "x86_64",
                Some(0x03) => "x86",
                Some(0xb7) => "aarch64",
                Some(0x28) => "aarch32",
                other => return Err(format!("an ELF library for machine {other:?}, which has no FMI 3.0 platform tuple")),
            };
            ("linux", arch)
        } else if at(0, 2) == Some(b"MZ") {
            let pe = u32_le(0x3c).map(|o| o as usize).filter(|&o| at(o, 4) == Some(b"PE\0\0"));
            let arch = match pe.and_then(|o| u16_le(o + 4)) {
                Some(0x8664) => "x86_64",
                Some(0x014c) => "x86",
                Some(0xaa64) => "aarch64",
                other => return Err(format!("a PE library for machine {other:?}, which has no FMI 3.0 platform tuple")),
            };
            ("windows", arch)
        } else if matches!(at(0, 4), Some([0xcf, 0xfa, 0xed, 0xfe])) {
            let arch = match u32_le(4) {
                Some(0x0100_0007) => "x86_64",
                Some(0x0100_000c) => "aarch64",
                other => return Err(format!("a Mach-O library for CPU type {other:?}, which has no FMI 3.0 platform tuple")),
            };
            ("darwin", arch)
        } else if matches!(at(0, 4), Some([0xca, 0xfe, 0xba, 0xbe])) {
            return Err("a universal (fat) Mach-O library: FMI 3.0 wants one library per architecture (x86_64-darwin, aarch64-darwin)".into());
        } else {
            return Err("not a shared library (no ELF, PE or Mach-O header)".into());
        };
        Ok(Platform { arch, system })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elf(machine: u16) -> Vec<u8> {
        let mut b = b"\x7fELF\x02\x01\x01".to_vec();
        b.resize(20, 0);
        b[18..20].copy_from_slice(&machine.to_le_bytes());
        b
    }

    fn pe(machine: u16) -> Vec<u8> {
        let mut b = vec![0u8; 0x90];
        b[..2].copy_from_slice(b"MZ");
        b[0x3c..0x40].copy_from_slice(&0x80u32.to_le_bytes());
        b[0x80..0x84].copy_from_slice(b"PE\0\0");
        b[0x84..0x86].copy_from_slice(&machine.to_le_bytes());
        b
    }

    #[test]
    fn headers_name_their_platform_tuple() {
        assert_eq!(Platform::of_library(&elf(0x3e)).unwrap().folder(), "x86_64-linux");
        assert_eq!(Platform::of_library(&elf(0xb7)).unwrap().folder(), "aarch64-linux");
        assert_eq!(Platform::of_library(&pe(0x8664)).unwrap().folder(), "x86_64-windows");
        assert_eq!(Platform::of_library(&pe(0x8664)).unwrap().extension(), "dll");
        let macho = [0xcf, 0xfa, 0xed, 0xfe, 0x0c, 0, 0, 1];
        assert_eq!(Platform::of_library(&macho).unwrap().folder(), "aarch64-darwin");
        assert!(Platform::of_library(&elf(0x99)).unwrap_err().contains("no FMI 3.0 platform tuple"));
        assert!(Platform::of_library(b"#!/bin/sh").unwrap_err().contains("not a shared library"));
    }

    #[test]
    fn the_library_built_here_is_in_the_host_folder() {
        // The test binary has the build target's format, as a cdylib built beside it does.
        let me = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let p = Platform::of_library(&me).unwrap();
        let arch = if cfg!(target_arch = "x86_64") { "x86_64" } else if cfg!(target_arch = "aarch64") { "aarch64" } else { p.arch };
        let system = if cfg!(target_os = "windows") { "windows" } else if cfg!(target_os = "macos") { "darwin" } else { "linux" };
        assert_eq!(p.folder(), format!("{arch}-{system}"));
    }
}
