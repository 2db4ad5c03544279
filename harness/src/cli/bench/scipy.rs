//! (d) of `railsim bench`: SciPy's `lsim` with first-order hold on the same
//! system (the independent reference model of tests/python) and the same
//! inputs as the bare loop, outputs the states and the carbody acceleration.

use std::path::{Path, PathBuf};
use std::process::Command;

/// tests/python (the reference model), from the working directory or the source tree.
fn reference_dir() -> Option<PathBuf> {
    [PathBuf::from("tests/python"), Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/python")].into_iter().find(|d| d.join("reference_model.py").exists())
}

/// Seconds `lsim` takes for `n` steps of `h` on the track record in `record_csv`
/// (front, and the rear `td` later), the vehicle with `params`.
pub fn lsim(python: &Path, record_csv: &Path, td: f64, n: usize, h: f64, speed: f64, params: &[(String, f64)]) -> Result<f64, String> {
    let dir = reference_dir().ok_or("tests/python/reference_model.py not found")?;
    let params: Vec<String> = params.iter().map(|(k, v)| format!("'{k}': {v}")).collect();
    let script = format!(
        r#"
import sys, time, numpy as np, scipy.signal
sys.path.insert(0, {dir:?})
import reference_model as rm
p = {{{params}}}
p['lateralLayout'] = int(p['lateralLayout']); p['longitudinalLayout'] = int(p['longitudinalLayout'])
veh = rm.Vehicle(p)
A, B = veh.A, veh.B
nx = A.shape[0]
c, dd = veh.ay_row()
C = np.vstack([np.eye(nx), c]); D = np.vstack([np.zeros((nx, B.shape[1])), dd])
d = np.loadtxt({csv:?}, delimiter=',', skiprows=1)
x, y = d[:, 0], d[:, 1]
L = x[-1] - x[0] + (x[1] - x[0])
def at(s): return np.interp(np.mod(s - x[0], L) + x[0], np.append(x, x[0] + L), np.append(y, y[0]))
t = np.arange({n} + 1) * {h}
U = np.zeros((t.size, B.shape[1])); U[:, 0] = at({v} * t); U[:, 3] = at({v} * t - {v} * {td})
sys_ = scipy.signal.StateSpace(A, B, C, D)
t0 = time.perf_counter()
scipy.signal.lsim(sys_, U, t, interp=True)
print(time.perf_counter() - t0)
"#,
        dir = dir.display().to_string(),
        csv = record_csv.display().to_string(),
        params = params.join(", "),
        v = speed,
    );
    let out = Command::new(python).arg("-c").arg(script).output().map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("lsim failed").to_string());
    }
    String::from_utf8_lossy(&out.stdout).trim().lines().last().and_then(|l| l.parse().ok()).ok_or_else(|| "python printed no time".into())
}
