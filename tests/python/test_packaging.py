"""Packages are byte-reproducible: repackaging an FMU from the same built library gives the
same bytes as target/fmu/X.fmu, which is byte for byte the FMU inside each shipped .ssp; and
scripts/build-ssp twice gives the same archives. Entries have fixed timestamps and order."""

import hashlib
import subprocess
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RELEASE = ROOT / "target/release"
FMU_DIR = ROOT / "target/fmu"
SSP_DIR = ROOT / "target/ssp"

# FMU -> its packager (scripts/build-fmu)
PACKAGERS = {"TwoAxleRailVehicle": "package-fmu", "SkyhookController": "package-skyhook-controller",
             "Coupler": "package-coupler", "TrackLine": "package-track-line"}


def require(*files: Path):
    for f in files:
        if not f.is_file():
            pytest.fail(f"{f} does not exist (scripts/build-fmu and scripts/build-ssp build it)", pytrace=False)


@pytest.mark.parametrize("name", sorted(PACKAGERS))
def test_a_repackaged_fmu_is_the_shipped_one_and_the_one_in_each_ssp(name, tmp_path):
    packager, library, shipped = RELEASE / PACKAGERS[name], RELEASE / f"lib{name}.so", FMU_DIR / f"{name}.fmu"
    require(packager, library, shipped)
    again = tmp_path / f"{name}.fmu"
    r = subprocess.run([str(packager), "--binary", str(library), "--out", str(again)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "linux64" in r.stdout
    assert again.read_bytes() == shipped.read_bytes()
    with zipfile.ZipFile(again) as z:
        infos = z.infolist()
        assert [i.filename for i in infos] == ["modelDescription.xml", f"binaries/linux64/{name}.so", "documentation/index.html"]
        assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}
    inside = 0
    for ssp in sorted(SSP_DIR.glob("*.ssp")):
        with zipfile.ZipFile(ssp) as z:
            if f"resources/{name}.fmu" in z.namelist():
                assert z.read(f"resources/{name}.fmu") == shipped.read_bytes(), ssp
                inside += 1
    if name != "Coupler":   # every shipped system has a vehicle and a TrackLine; the train the couplers
        assert inside >= 1


def test_packaging_merges_binaries_built_elsewhere(tmp_path):
    """--binaries adds another build's binaries/<platform>/ (here a Windows library's header
    under win64/) beside the host's linux64, in folder order; a library whose header names
    another platform than its folder is refused with exit 2."""
    packager, library = RELEASE / "package-coupler", RELEASE / "libCoupler.so"
    require(packager, library)
    pe = bytearray(0x100)
    pe[:2], pe[0x3c:0x40], pe[0x80:0x84], pe[0x98:0x9a] = b"MZ", (0x80).to_bytes(4, "little"), b"PE\0\0", b"\x0b\x02"
    (tmp_path / "other/win64").mkdir(parents=True)
    (tmp_path / "other/win64/Coupler.dll").write_bytes(bytes(pe))
    out = tmp_path / "Coupler.fmu"
    r = subprocess.run([str(packager), "--binary", str(library), "--binaries", str(tmp_path / "other"), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(out) as z:
        assert z.namelist() == ["modelDescription.xml", "binaries/linux64/Coupler.so", "binaries/win64/Coupler.dll", "documentation/index.html"]
        assert z.read("binaries/win64/Coupler.dll") == bytes(pe)
    (tmp_path / "bad/darwin64").mkdir(parents=True)
    (tmp_path / "bad/darwin64/Coupler.dylib").write_bytes(bytes(pe))
    r = subprocess.run([str(packager), "--binary", str(library), "--binaries", str(tmp_path / "bad"), "--out", str(tmp_path / "x.fmu")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "a win64 library in the darwin64 folder" in r.stderr, r.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_build_ssp_is_byte_reproducible(tmp_path):
    require(*(FMU_DIR / f"{n}.fmu" for n in PACKAGERS))
    digests = []
    for run in ("a", "b"):
        r = subprocess.run([str(ROOT / "scripts/build-ssp"), str(tmp_path / run)], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        digests.append({p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted((tmp_path / run).glob("*.ssp"))})
    assert digests[0] == digests[1] and {"ActiveSkyhook.ssp", "ThreeCarTrain.ssp"} <= set(digests[0])
    with zipfile.ZipFile(tmp_path / "a/ThreeCarTrain.ssp") as z:
        infos = z.infolist()
        assert infos[0].filename == "SystemStructure.ssd"
        assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}
        assert all(i.compress_type == zipfile.ZIP_STORED for i in infos if i.filename.endswith(".fmu"))


def test_the_fmi3_edition_repackages_to_the_same_bytes(tmp_path):
    """package-fmu3 writes the same reproducible zip, with the FMI 3.0 platform folder."""
    packager, library = RELEASE / "package-fmu3", RELEASE / "libTwoAxleRailVehicleFmi3.so"
    shipped = FMU_DIR / "TwoAxleRailVehicle-fmi3.fmu"
    require(packager, library, shipped)
    again = tmp_path / "again.fmu"
    r = subprocess.run([str(packager), "--binary", str(library), "--out", str(again)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "x86_64-linux" in r.stdout, r.stderr
    assert again.read_bytes() == shipped.read_bytes()
    with zipfile.ZipFile(again) as z:
        infos = z.infolist()
        assert [i.filename for i in infos] == ["modelDescription.xml", "binaries/x86_64-linux/TwoAxleRailVehicle.so", "documentation/index.html"]
        assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}
    r = subprocess.run([str(packager), "--binary", str(FMU_DIR / "TwoAxleRailVehicle.fmu"), "--out", str(tmp_path / "x.fmu")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "not a shared library" in r.stderr
