//! The FMI 2.0 platform folders of an FMU's `binaries/` (standard, 2.0.4, section 2.3):
//! which one a built shared library belongs in, read from the library's own header, so
//! that a library cross-built for another target lands in that target's folder.

use std::fmt;

/// An FMI 2.0 platform: operating system and word size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    Darwin32,
    Darwin64,
    Linux32,
    Linux64,
    Win32,
    Win64,
}

/// Every platform, in the order of their folder names.
pub const PLATFORMS: [Platform; 6] = [Platform::Darwin32, Platform::Darwin64, Platform::Linux32, Platform::Linux64, Platform::Win32, Platform::Win64];

impl Platform {
    /// The folder under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Darwin32 => "darwin32",
            Platform::Darwin64 => "darwin64",
            Platform::Linux32 => "linux32",
            Platform::Linux64 => "linux64",
            Platform::Win32 => "win32",
            Platform::Win64 => "win64",
        }
    }

    /// The shared library's file extension on the platform.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Darwin32 | Platform::Darwin64 => "dylib",
            Platform::Linux32 | Platform::Linux64 => "so",
            Platform::Win32 | Platform::Win64 => "dll",
        }
    }

    /// The platform of a folder name (`linux64`).
    pub fn from_folder(name: &str) -> Option<Platform> {
        PLATFORMS.into_iter().find(|p| p.folder() == name)
    }

    /// The platform a shared library was built for, from its header: ELF (Linux), PE
    /// (Windows) or Mach-O (macOS), 32 or 64 bit.
    pub fn of_library(bytes: &[u8]) -> Result<Platform, String> {
        let at = |i: usize, n: usize| bytes.get(i..i + n);
        if at(0, 4) == Some(b"\x7fELF") {
            return match bytes.get(4) {
                Some(1) => Ok(Platform::Linux32),
                Some(2) => Ok(Platform::Linux64),
                _ => Err("an ELF file of unknown class (neither 32 nor 64 bit)".into()),
            };
        }
        if at(0, 2) == Some(b"MZ") {
            // The PE header's offset is at 0x3c; the optional header's magic tells 32 from 64 bit.
            let pe = at(0x3c, 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
            let magic = pe.filter(|&o| at(o, 4) == Some(b"PE\0\0")).and_then(|o| at(o + 24, 2));
            return match magic {
                Some([0x0b, 0x01]) => Ok(Platform::Win32),
                Some([0x0b, 0x02]) => Ok(Platform::Win64),
                _ => Err("a DOS/PE file without a PE32 or PE32+ header".into()),
            };
        }
        match at(0, 4) {
            // MH_MAGIC / MH_MAGIC_64, little endian (x86, arm64).
            Some([0xce, 0xfa, 0xed, 0xfe]) => Ok(Platform::Darwin32),
            Some([0xcf, 0xfa, 0xed, 0xfe]) => Ok(Platform::Darwin64),
            // A universal (fat) binary: one file for several architectures, 64 bit on every current Mac.
            Some([0xca, 0xfe, 0xba, 0xbe]) => Ok(Platform::Darwin64),
            _ => Err("not a shared library (no ELF, PE or Mach-O header)".into()),
        }
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}

/// The folder names, for messages.
pub fn folder_list() -> String {
    PLATFORMS.map(Platform::folder).join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A minimal PE image: `MZ`, the PE offset at 0x3c, `PE\0\0`, a COFF header, the optional header's magic.
    fn pe(magic: [u8; 2]) -> Vec<u8> {
        let mut b = vec![0u8; 0x80 + 26];
        b[..2].copy_from_slice(b"MZ");
        b[0x3c..0x40].copy_from_slice(&0x80u32.to_le_bytes());
        b[0x80..0x84].copy_from_slice(b"PE\0\0");
        b[0x80 + 24..0x80 + 26].copy_from_slice(&magic);
        b
    }

    #[test]
    fn headers_name_their_platform() {
        assert_eq!(Platform::of_library(b"\x7fELF\x02\x01\x01rest"), Ok(Platform::Linux64));
        assert_eq!(Platform::of_library(b"\x7fELF\x01\x01\x01rest"), Ok(Platform::Linux32));
        assert_eq!(Platform::of_library(&pe([0x0b, 0x02])), Ok(Platform::Win64));
        assert_eq!(Platform::of_library(&pe([0x0b, 0x01])), Ok(Platform::Win32));
        assert_eq!(Platform::of_library(&[0xcf, 0xfa, 0xed, 0xfe, 7, 0, 0, 1]), Ok(Platform::Darwin64));
        assert!(Platform::of_library(b"#!/bin/sh\n").unwrap_err().contains("not a shared library"));
        assert!(Platform::of_library(b"MZ").is_err());
    }

    #[test]
    fn the_library_built_here_is_in_the_host_folder() {
        // The test binary has the build target's format, as a cdylib built beside it does.
        let me = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let want = if cfg!(target_os = "windows") {
            "win"
        } else if cfg!(target_os = "macos") {
            "darwin"
        } else {
            "linux"
        };
        let bits = if cfg!(target_pointer_width = "64") { "64" } else { "32" };
        assert_eq!(Platform::of_library(&me).unwrap().folder(), format!("{want}{bits}"));
    }

    #[test]
    fn folders_and_extensions() {
        for p in PLATFORMS {
            assert_eq!(Platform::from_folder(p.folder()), Some(p));
        }
        assert_eq!(Platform::Win64.extension(), "dll");
        assert_eq!(Platform::Darwin64.extension(), "dylib");
        assert_eq!(Platform::from_folder("linux65"), None);
    }
}
