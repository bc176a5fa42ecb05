//! Small PSB-like folders for the batch tests: stretched icospheres (ellipsoids along x) with
//! ground truths cut across x.

use std::path::Path;
use std::sync::Mutex;

use imseg_eval::{Model, Progress, SummaryLine};
use imseg_halfedge::TriangleSoup;
use imseg_halfedge::generators::icosphere;

/// An ellipsoid with semi-axes (`stretch`, 1, 1): an icosphere of `level` stretched along x.
pub fn ellipsoid(level: u32, stretch: f64) -> TriangleSoup {
    let mut s = icosphere(level);
    for p in &mut s.positions {
        p[0] *= stretch;
    }
    s
}

/// The x coordinate of each face centroid.
fn centroid_x(s: &TriangleSoup) -> Vec<f64> {
    s.triangles
        .iter()
        .map(|t| t.iter().map(|&v| s.positions[v as usize][0]).sum::<f64>() / 3.0)
        .collect()
}

fn write_off(path: &Path, s: &TriangleSoup) {
    let mut bytes = Vec::new();
    imseg_halfedge::io::write_off(&mut bytes, s).expect("writes to memory");
    std::fs::write(path, bytes).expect("writes the mesh");
}

fn write_seg(path: &Path, labels: &[u32]) {
    let text: String = labels.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(path, text).expect("writes the truth");
}

/// A PSB-like folder under `root`: `off/<id>.off` for each id, with two truths each, two
/// segments (x > 0) and three (cut at ±stretch/3), so that `-k from-gt` takes 2 (the
/// median's tie goes to the smaller count).
pub fn psb(root: &Path, ids: &[u32]) {
    std::fs::create_dir_all(root.join("off")).unwrap();
    for (i, &id) in ids.iter().enumerate() {
        let stretch = 2.5 + 0.25 * i as f64;
        let s = ellipsoid(2, stretch);
        write_off(&root.join("off").join(format!("{id}.off")), &s);
        let seg = root.join("seg").join(id.to_string());
        std::fs::create_dir_all(&seg).unwrap();
        let cx = centroid_x(&s);
        let two: Vec<u32> = cx.iter().map(|&x| u32::from(x > 0.0)).collect();
        let third = stretch / 3.0;
        let three: Vec<u32> = cx
            .iter()
            .map(|&x| u32::from(x > -third) + u32::from(x > third))
            .collect();
        write_seg(&seg.join(format!("{id}_0.seg")), &two);
        write_seg(&seg.join(format!("{id}_1.seg")), &three);
    }
}

/// A flat folder: `<name>.off` for each name, without truth.
pub fn flat(root: &Path, names: &[&str]) {
    std::fs::create_dir_all(root).unwrap();
    for (i, name) in names.iter().enumerate() {
        write_off(
            &root.join(format!("{name}.off")),
            &ellipsoid(2, 2.0 + 0.5 * i as f64),
        );
    }
}

/// A [`Progress`] that records what it is told, one line per call.
#[derive(Debug, Default)]
pub struct Recorder(pub Mutex<Vec<String>>);

impl Recorder {
    fn push(&self, event: String) {
        self.0.lock().unwrap().push(event);
    }

    /// The events, sorted (workers report in completion order).
    pub fn sorted(&self) -> Vec<String> {
        let mut e = self.0.lock().unwrap().clone();
        e.sort();
        e
    }
}

impl Progress for Recorder {
    fn skipped(&self, model: &Model) {
        self.push(format!("skipped {}", model.name));
    }
    fn resumed(&self, skipped: usize, total: usize, _out: &Path) {
        self.push(format!("resumed {skipped}/{total}"));
    }
    fn started(&self, model: &Model) {
        self.push(format!("started {}", model.name));
    }
    fn passed(&self, _done: usize, _total: usize, model: &Model, why: &str) {
        self.push(format!("passed {}: {why}", model.name));
    }
    fn finished(&self, _done: usize, _total: usize, line: &SummaryLine) {
        self.push(format!("finished {}", line.model));
    }
}

/// `value` without what differs between runs: wall times, and the folder names.
pub fn without_times(mut value: serde_json::Value) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| k != "dirs" && !k.contains("seconds"));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut value);
    value
}
