//! Command-line arguments. Every flag named by an issue keeps exactly that name.

use imseg_decimate::Decimator;
use imseg_eval::KRule;
use imseg_halfedge::io::Format;
use imseg_laplacian::MassKind;
use imseg_render::UpAxis;
use imseg_segment::KChoice;
use imseg_segment::band::Operator;
use imseg_segment::embedding::EmbeddingKind;
use imseg_segment::gaps::GapRule;
use imseg_segment::pipeline::Method;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Segment triangle meshes into meaningful parts with the eigenfunctions of the
/// Laplace–Beltrami operator (de Goes, Goldenstein, Velho: "Intrinsic Mesh Segmentation").
///
/// Exit codes: 0 success, 1 runtime failure, 2 usage or input error (the message names the
/// file and the line or element that is wrong). Progress bars go to stderr and are hidden when
/// stderr is not a terminal; reports go to stdout.
#[derive(Debug, Parser)]
#[command(name = "imseg", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Mesh statistics: counts, components, boundary loops, genus, manifoldness, bounding box,
    /// surface area, and what cleaning repaired.
    Info(InfoArgs),
    /// The band: the lowest eigenvalues of the Laplace–Beltrami operator (L x = λ M x), their
    /// gaps and residuals. Meshes above --proxy-threshold vertices are decimated to a
    /// --proxy-vertex proxy first, as in the paper; --full solves on the mesh itself.
    Spectrum(SpectrumArgs),
    /// Band-preservation study (the paper's Figure 3): the band at several decimation levels,
    /// the relative deviation from the finest level, CSV and an SVG plot.
    Band(BandArgs),
    /// Segment a mesh: the paper's band and eigenvectors on a multiresolution solver, then
    /// parts snapped to creases (`--method kmeans` or `--paper` for the paper's k-means).
    /// Without a mesh argument, segments the bundled cat (data/cat.obj) into a fresh folder
    /// named on stderr.
    Segment(SegmentArgs),
    /// Draw a mesh coloured by a segmentation into a PNG (software z-buffer, several views).
    Render(RenderArgs),
    /// Princeton Segmentation Benchmark metrics of a predicted segmentation against one or
    /// more ground truths: 1 − Rand Index, Hamming distance (Rm, Rf), GCE, LCE, Cut Discrepancy.
    Eval(EvalArgs),
    /// Segment every mesh in a folder (PSB layout `off/<id>.off` with `seg/<id>/*.seg`
    /// understood), evaluate against ground truth where present, resumable, shardable.
    Batch(BatchArgs),
    /// Merge the JSON-lines summaries of one or more batch output folders into one table
    /// (per-category and overall means).
    #[command(name = "batch-report")]
    BatchReport(BatchReportArgs),
}

/// `imseg eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The mesh the labels refer to (needed for face areas and cut distances).
    #[arg(long)]
    pub mesh: PathBuf,
    /// The predicted per-face labels (.seg).
    pub pred: PathBuf,
    /// One or more ground-truth segmentations (.seg); metrics are averaged over them.
    #[arg(required = true)]
    pub truths: Vec<PathBuf>,
    /// Print one JSON object on stdout instead of the human report.
    #[arg(long)]
    pub json: bool,
    /// Score the prediction as it is, without first splitting every segment into its
    /// face-connected pieces (the benchmark's preprocessing, on by default).
    #[arg(long)]
    pub no_component_split: bool,
}

/// `imseg batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Folder of meshes (searched for .off/.obj/.ply[.gz]; PSB layout: `DIR/off/*.off`).
    pub dir: PathBuf,
    /// Output folder: per-model `.seg` and `.json`, plus `summary.jsonl`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Segments per model: `auto`, `from-gt` (the benchmark's ByModel count: the most common
    /// segment count of the model's ground truths, ties toward the median), or a number.
    #[arg(short = 'k', long = "k", default_value = "auto", value_parser = KRule::parse)]
    pub k: KRule,
    /// Process only shard i of n (`i/n`, 0-based): the sorted file list is split
    /// deterministically, so a cluster job array can run the shards anywhere.
    #[arg(long, value_name = "i/n")]
    pub shard: Option<String>,
    /// Models processed at once (default: one per core, the fastest measured; the results do
    /// not depend on it).
    #[arg(long, default_value_t = imseg_eval::default_jobs())]
    pub jobs: usize,
    #[command(flatten)]
    pub band: BandOptions,
    #[command(flatten)]
    pub method: MethodArgs,
    #[command(flatten)]
    pub segmentation: SegmentationArgs,
    /// Score the labels as they are, without first splitting every predicted segment into
    /// its face-connected pieces (the benchmark's preprocessing, on by default).
    #[arg(long)]
    pub no_component_split: bool,
    /// Also write one mesh per segment of every model into `OUT/<model>/` (as `segment
    /// --parts`).
    #[arg(long)]
    pub parts: bool,
    /// Format of the --parts files (default: each model's own).
    #[arg(long, value_enum, value_name = "FORMAT", requires = "parts")]
    pub parts_format: Option<PartsFormat>,
}

/// `imseg batch-report`.
#[derive(Debug, Args)]
pub struct BatchReportArgs {
    /// Batch output folders (each with a `summary.jsonl`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Print one JSON object on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The segmentation method, shared by `segment` and `batch`.
#[derive(Debug, Args, Clone)]
pub struct MethodArgs {
    /// How the eigenvectors become segments.
    #[arg(long, value_enum, default_value_t = Method::Parts)]
    pub method: Method,
    /// Reproduce the paper exactly: k-means on the first k eigenvectors, no snapping, no
    /// merging, no island merging (implies --method kmeans).
    #[arg(long)]
    pub paper: bool,
    /// With --method parts: embed with the prolongated proxy band alone, without refining
    /// the first k eigenvectors at full resolution (no fine factorization; faster).
    #[arg(long)]
    pub prolongated_band: bool,
}

/// The mesh format of `--parts` files.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum PartsFormat {
    /// Wavefront OBJ.
    Obj,
    /// OFF.
    Off,
    /// Binary PLY with each face's colour and its `face_id` in the input.
    Ply,
    /// Binary STL.
    Stl,
    /// glTF 2.0 binary, one part per file.
    Glb,
}

/// The segmentation as files: per-part meshes, groups, nodes, vertex labels, index maps.
#[derive(Debug, Args, Clone, Default)]
pub struct PartsArgs {
    /// Write one mesh per segment into this existing folder (`<stem>.part-<label>.<ext>`), plus
    /// `<stem>.parts.json` (label, face and vertex counts, area, bounding box, file of each).
    #[arg(long, value_name = "DIR")]
    pub parts: Option<PathBuf>,
    /// Format of the --parts files (default: the input's format).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub parts_format: Option<PartsFormat>,
    /// Write one OBJ with a group `g segment_<label>` per segment.
    #[arg(long, value_name = "FILE.obj")]
    pub obj_groups: Option<PathBuf>,
    /// Write one glTF binary with a node `segment_<label>` per segment (statistics in its
    /// extras, the input face of every triangle as `_FACE_ID`, the segment's colour).
    #[arg(long, value_name = "FILE.glb")]
    pub glb: Option<PathBuf>,
    /// Write one label per input vertex (the majority of its faces, ties to the smallest
    /// label; -1 for a vertex no face uses).
    #[arg(long, value_name = "FILE")]
    pub vertex_labels: Option<PathBuf>,
    /// Write, per segment, the input face of each of its faces and the input vertex of each of
    /// its vertices, as JSON (the way back from the parts to the input).
    #[arg(long, value_name = "FILE.json")]
    pub index_map: Option<PathBuf>,
}

/// Picture options shared by `render` and `segment --png`.
#[derive(Debug, Args, Clone)]
pub struct PictureArgs {
    /// Number of views side by side, 360/N degrees apart around the up axis.
    #[arg(long, default_value_t = 3)]
    pub views: u32,
    /// Size of each view in pixels (square).
    #[arg(long, default_value_t = 1024)]
    pub size: u32,
    /// The model axis drawn upwards.
    #[arg(long, value_enum, default_value_t = UpAxis::Y)]
    pub up: UpAxis,
    /// Do not draw dark lines on segment boundaries.
    #[arg(long)]
    pub no_boundaries: bool,
}

/// `imseg render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The mesh: .obj, .off, .ply or .stl, optionally .gz.
    pub mesh: PathBuf,
    /// Per-face labels (PSB .seg, one line per face of the mesh file). Without it the mesh is
    /// drawn in one colour.
    #[arg(long, value_name = "FILE.seg")]
    pub seg: Option<PathBuf>,
    /// The PNG to write.
    #[arg(short = 'o', long = "output", value_name = "FILE.png")]
    pub output: PathBuf,
    #[command(flatten)]
    pub picture: PictureArgs,
    /// Read the mesh in this format whatever its name says; needed when the mesh is `-`.
    #[arg(long, value_enum)]
    pub format: Option<Format>,
}

/// How the input is read and cleaned.
#[derive(Debug, Args, Clone, Default)]
pub struct CleanArgs {
    /// Read the mesh in this format whatever its name says; needed when the mesh is `-`
    /// (standard input, gzip-compressed or not).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Weld vertices with exactly equal coordinates before building the mesh.
    #[arg(long)]
    pub weld: bool,
    /// Refuse non-manifold edges and vertices with an error instead of splitting them.
    #[arg(long)]
    pub reject_non_manifold: bool,
}

/// `imseg info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The mesh: .obj, .off, .ply or .stl, optionally gzip-compressed (.gz).
    pub mesh: PathBuf,
    /// Print one JSON object on stdout instead of the human report.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub clean: CleanArgs,
}

/// The band's size, mass and resolution, shared by every command that computes a band
/// (`spectrum`, `segment`, `batch` and the band study `band`).
#[derive(Debug, Args, Clone)]
pub struct BandBase {
    /// Number of eigenvalues in the band.
    #[arg(long, default_value_t = 40)]
    pub band: usize,
    /// Mass matrix.
    #[arg(long, value_enum, default_value_t = MassKind::Voronoi)]
    pub mass: MassKind,
    /// Compute the band on the full-resolution mesh, never on a proxy (`band`: also at full
    /// resolution, the reference the deviations are then taken from).
    #[arg(long)]
    pub full: bool,
    /// Decimation backend for the proxy (`band`: for every level).
    #[arg(long, value_enum, default_value_t = Decimator::Qem)]
    pub decimator: Decimator,
}

/// Shared options of the band computation on a proxy.
#[derive(Debug, Args, Clone)]
pub struct BandOptions {
    #[command(flatten)]
    pub base: BandBase,
    /// Vertex count of the decimated proxy on which the band is computed.
    #[arg(long, default_value_t = 2000)]
    pub proxy: usize,
    /// Meshes with more vertices than this are decimated to the proxy (the paper uses 3000).
    #[arg(long, default_value_t = 3000)]
    pub proxy_threshold: usize,
    /// Residual tolerance of the band's eigen-solve on the proxy (on the mesh itself the
    /// solver's 1e-10 applies). The proxy's pairs only rank gaps and seed the refinement;
    /// 1e-10 reproduces the strict solve of earlier versions.
    #[arg(long, default_value = "1e-7")]
    pub proxy_tol: f64,
}

/// `imseg spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    /// The mesh: .obj, .off, .ply or .stl, optionally .gz.
    pub mesh: PathBuf,
    #[command(flatten)]
    pub band: BandOptions,
    /// Which operator's spectrum.
    #[arg(long, value_enum, default_value_t = Operator::Generalized)]
    pub operator: Operator,
    /// Print one JSON object on stdout instead of the human report.
    #[arg(long)]
    pub json: bool,
    /// Write an SVG plot of the band with the large gaps marked (the paper's Figure 1).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub clean: CleanArgs,
}

/// `imseg band`.
#[derive(Debug, Args)]
pub struct BandArgs {
    /// The mesh: .obj, .off, .ply or .stl, optionally .gz.
    pub mesh: PathBuf,
    /// Decimation levels (vertex counts), comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1000,2000,3000,4000")]
    pub levels: Vec<usize>,
    #[command(flatten)]
    pub base: BandBase,
    /// Write the table (level, index, eigenvalue, relative deviation) as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write an SVG plot in the style of the paper's Figure 3.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the human report.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub clean: CleanArgs,
}

/// `imseg segment`.
#[derive(Debug, Args)]
pub struct SegmentArgs {
    /// The mesh: .obj, .off, .ply or .stl, optionally .gz. Default: the bundled data/cat.obj, with
    /// outputs in a fresh folder.
    pub mesh: Option<PathBuf>,
    /// Number of segments: a number, or `auto` (read off the merges with the parts stages; the
    /// best-ranked gap candidate in [2, 20] with `--method kmeans`).
    #[arg(short = 'k', long = "k", default_value = "auto", value_parser = parse_k)]
    pub k: KChoice,
    /// Segment at every gap candidate (the paper's hierarchy); needs --out.
    #[arg(long)]
    pub hierarchy: bool,
    /// Output folder for --hierarchy (one .seg, and .ply with --ply, per level) and for the
    /// default run.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write per-face labels as a PSB .seg file.
    #[arg(long, value_name = "FILE")]
    pub seg: Option<PathBuf>,
    /// Write a binary PLY with per-face colours and an integer `label` face property. With
    /// --hierarchy, any value turns on one PLY per level in --out.
    #[arg(long, value_name = "FILE")]
    pub ply: Option<PathBuf>,
    /// Write a PNG picture of the segmentation (several views side by side).
    #[arg(long, value_name = "FILE.png")]
    pub png: Option<PathBuf>,
    #[command(flatten)]
    pub picture: PictureArgs,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub files: PartsArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    #[command(flatten)]
    pub band: BandOptions,
    #[command(flatten)]
    pub segmentation: SegmentationArgs,
    #[command(flatten)]
    pub clean: CleanArgs,
}

/// The segmentation flags `segment` and `batch` share beside the band and the method: how
/// `-k auto` ranks gaps, how vertices are embedded, and the refinement's tolerance.
#[derive(Debug, Args)]
pub struct SegmentationArgs {
    /// Gap ranking rule for -k auto and --hierarchy.
    #[arg(long, value_enum, default_value_t = GapRule::DEFAULT)]
    pub gap_rule: GapRule,
    /// Embedding of the vertices.
    #[arg(long, value_enum, default_value_t = EmbeddingKind::Paper)]
    pub embedding: EmbeddingKind,
    /// Residual tolerance of the full-resolution refinement.
    #[arg(long, default_value_t = imseg_segment::options::SegmentOptions::default().tol)]
    pub tol: f64,
}

/// `-k` of `segment`, parsed once into the library's type by the library's own rule.
fn parse_k(s: &str) -> Result<KChoice, String> {
    s.parse()
        .map_err(|e: imseg_segment::PipelineError| e.to_string())
}
