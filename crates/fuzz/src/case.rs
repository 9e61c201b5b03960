//! Cases: one mutation of one base. The draws come from a proptest
//! strategy run by a deterministic `TestRunner` (ChaCha, seeded from the
//! run's seed), so a seed always gives the same cases.

use crate::bases::{Base, Sites};
use crate::class::{Class, Kind};
use crate::json_doc::{self, Edit, JsonLoc};
use crate::site::{number_must_be_rejected, replacement, Leaf, Meaning, SetKind, Site};
use crate::{bytes, toml_doc};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Whether an impossible value inside a log's domain payload (`task`,
/// `command`, `state`: a table, object or robot id out of range, a NaN
/// coordinate) must be rejected when the log is read. The harness's
/// policy: yes, like anywhere else (`RELIABILITY.md`, "Fuzzing").
pub const LOG_PAYLOADS_MUST_BE_CHECKED: bool = true;

/// Whether NaN and the infinities in a log's value fields (`utility`,
/// `reward`, `q`), which a writer records as `"NaN"`, `"inf"`, `"-inf"`,
/// may be accepted when read (the reader refuses them, `SCHEMA.md`). The harness's policy: no
/// (a NaN accepted anywhere is a failure).
pub const LOG_NON_FINITE_VALUES_ALLOWED: bool = false;

/// One mutated input, and what the harness expects of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Which kind of input.
    pub kind: Kind,
    /// The base's name.
    pub base: String,
    /// The mutation.
    pub class: Class,
    /// The mutated field's path (none for raw byte mutations).
    pub field: Option<String>,
    /// For a log: the mutated line (1-based).
    pub line: Option<usize>,
    /// Texts that count as naming the field in an error (besides its path
    /// and name): the name of the table or object it belongs to.
    pub aliases: Vec<String>,
    /// What the mutation wrote (`objects[2].reward = nan`).
    pub what: String,
    /// Whether the input must be rejected.
    pub must_reject: bool,
    /// Whether the field lies in a log's domain payload.
    pub payload: bool,
    /// The mutated input.
    pub input: Vec<u8>,
}

/// The raw draws of one case.
#[derive(Clone, Debug)]
struct Draw {
    class: Class,
    base: u64,
    group: u64,
    site: u64,
    aux: u64,
    aux2: u64,
}

/// How often each class is drawn, relative to a raw byte class: a field
/// class three times as often, so that most cases stay well-formed; but
/// NaN and the infinities in a decision file only as often, since JSON
/// has no such numbers and the program writes none (each is a syntax
/// error there, like a raw byte mutation).
pub fn weight(kind: Kind, class: Class) -> usize {
    let non_finite = matches!(class, Class::Nan | Class::PosInf | Class::NegInf);
    if class.is_raw() || (kind == Kind::Decision && non_finite) {
        1
    } else {
        3
    }
}

fn weighted(kind: Kind) -> Vec<Class> {
    kind.classes().into_iter().flat_map(|c| vec![c; weight(kind, c)]).collect()
}

fn draws(kind: Kind) -> BoxedStrategy<Draw> {
    (
        proptest::sample::select(weighted(kind)),
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
        any::<u64>(),
    )
        .prop_map(|(class, base, group, site, aux, aux2)| Draw {
            class,
            base,
            group,
            site,
            aux,
            aux2,
        })
        .boxed()
}

/// Makes the cases of one kind from its bases, deterministically.
pub struct Generator<'b> {
    kind: Kind,
    bases: &'b [Base],
    runner: TestRunner,
    strategy: BoxedStrategy<Draw>,
}

impl<'b> Generator<'b> {
    /// A generator over `bases` (all of `kind`), seeded by `seed`.
    pub fn new(kind: Kind, bases: &'b [Base], seed: u64) -> Generator<'b> {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8] = kind as u8;
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &key);
        let config = Config { failure_persistence: None, ..Config::default() };
        Generator {
            kind,
            bases,
            runner: TestRunner::new_with_rng(config, rng),
            strategy: draws(kind),
        }
    }

    /// The next case.
    pub fn next_case(&mut self) -> Case {
        let draw = self
            .strategy
            .new_tree(&mut self.runner)
            .expect("a tuple of `select` and `any` always generates")
            .current();
        let usable: Vec<&Base> = self.bases.iter().filter(|b| b.has(draw.class)).collect();
        let base = usable[(draw.base % usable.len().max(1) as u64) as usize];
        make(self.kind, base, &draw)
    }
}

fn pick<T>(items: &[T], x: u64) -> &T {
    &items[(x % items.len() as u64) as usize]
}

fn make(kind: Kind, base: &Base, d: &Draw) -> Case {
    let mut case = Case {
        kind,
        base: base.name.clone(),
        class: d.class,
        field: None,
        line: None,
        aliases: Vec::new(),
        what: String::new(),
        must_reject: false,
        payload: false,
        input: Vec::new(),
    };
    if d.class.is_raw() {
        case.input = bytes::apply(base.text.as_bytes(), d.class, d.aux, d.aux2);
        case.what = format!("{} (a {}, b {})", d.class, d.aux, d.aux2);
        return case;
    }
    let strata = &base.by_class[&d.class];
    let groups: &Vec<Vec<usize>> = pick(strata, d.group);
    let group: &Vec<usize> = pick(groups, d.group >> 32);
    let i = *pick(group, d.site);
    match &base.sites {
        Sites::Toml(sites) => toml_case(&mut case, base, &sites[i], d),
        Sites::Json(sites) => json_case(&mut case, base, &sites[i], d),
    }
    case
}

/// Names of the table or object a scenario field belongs to.
fn owner_aliases(base: &Base, path: &str) -> Vec<String> {
    let sc = &base.scenario;
    let index = |prefix: &str| {
        path.strip_prefix(prefix)
            .and_then(|r| r.split(']').next())
            .and_then(|n| n.parse::<usize>().ok())
    };
    let name = if let Some(i) = index("tables[") {
        sc.layout.tables.get(i).map(|t| t.name.clone())
    } else if let Some(i) = index("objects[") {
        sc.layout.objects.get(i).map(|o| o.name.clone())
    } else {
        None
    };
    name.map(|n| vec![format!("`{n}`")]).unwrap_or_default()
}

fn toml_case(case: &mut Case, base: &Base, site: &Site<toml_doc::TomlLoc>, d: &Draw) {
    let (text, new) = toml_doc::apply(&base.text, site, d.class, &base.ctx);
    case.input = text.into_bytes();
    case.field = Some(site.path.clone());
    case.aliases = owner_aliases(base, &site.path);
    case.what = match new {
        Some(v) => format!("{} = {v:?}", site.path),
        None => format!("{} {}", site.path, d.class),
    };
    case.must_reject = match d.class {
        c if c.is_numeric() => {
            let v = new.unwrap_or(f64::NAN);
            match mobipick::ranges::range_of(&mobipick::ranges::pattern_of(&site.path)) {
                Some(r) => !r.contains(v),
                // Unranged numbers (the seed) are unsigned integers.
                None => true,
            }
        }
        // TOML has no duplicate keys; a set lists each value once; tuples
        // and `size` have a fixed length.
        Class::OutsideSet | Class::Duplicated => true,
        _ => false,
    };
}

/// NaN and the infinities as a JSON text: the log schema's own strings in
/// its number fields; elsewhere (JSON has none) a bare token, a string or
/// an overflowing number, by `pick`.
fn non_finite(class: Class, schema_number: bool, pick: u64) -> String {
    let forms: [&str; 3] = match class {
        Class::Nan => ["NaN", "\"NaN\"", "null"],
        Class::PosInf => ["Infinity", "\"inf\"", "1e999"],
        _ => ["-Infinity", "\"-inf\"", "-1e999"],
    };
    if schema_number {
        forms[1].to_string()
    } else {
        forms[(pick % 3) as usize].to_string()
    }
}

fn json_number(v: f64, integer: bool) -> String {
    if integer && v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

fn json_case(case: &mut Case, base: &Base, site: &Site<JsonLoc>, d: &Draw) {
    let segs = &site.loc.segs;
    let (edit, what) = match d.class {
        c @ (Class::Nan | Class::PosInf | Class::NegInf) => {
            let schema_number = base.kind == crate::Kind::Log
                && !site.payload
                && matches!(site.meaning, Meaning::Magnitude | Meaning::Value);
            // `null` is how serde_json writes a NaN float, but it is also
            // `None` of an optional id: only floats get it.
            let float = matches!(site.leaf, Leaf::Number { integer: false, .. });
            let raw = non_finite(c, schema_number, if float { d.aux } else { d.aux % 2 });
            (Edit::Replace(raw.clone()), raw)
        }
        c @ (Class::Negative | Class::Huge) => {
            let Leaf::Number { value, integer } = site.leaf else { unreachable!("admits numbers") };
            let raw = json_number(replacement(c, value), integer && c == Class::Negative);
            (Edit::Replace(raw.clone()), raw)
        }
        Class::OutsideSet => match site.set {
            Some(SetKind::Pan) => {
                (Edit::Replace(base.ctx.outside_pan.to_string()), base.ctx.outside_pan.to_string())
            }
            Some(SetKind::Lift) => (
                Edit::Replace(base.ctx.outside_lift.to_string()),
                base.ctx.outside_lift.to_string(),
            ),
            _ if site.loc.is_key => {
                let new = format!("NoSuch{}", site.leaf_name());
                (Edit::Rename(new.clone()), format!("key {new}"))
            }
            _ => {
                let new = format!("\"no_such_{}\"", site.leaf_name());
                (Edit::Replace(new.clone()), new)
            }
        },
        Class::OutOfRangeId => {
            let kind = site.id.expect("admits ids");
            let v = base.ctx.out_of_range(kind, d.aux).to_string();
            (Edit::Replace(v.clone()), v)
        }
        Class::Deleted => (Edit::Delete, "deleted".into()),
        _ => (Edit::Duplicate, "written twice".into()),
    };
    case.field = Some(site.path.clone());
    case.payload = site.payload;
    case.what = format!("{} = {what}", site.path);
    let log_value = base.kind == Kind::Log && !site.payload && site.meaning == Meaning::Value;
    case.must_reject = match d.class {
        Class::Nan | Class::PosInf | Class::NegInf if log_value => !LOG_NON_FINITE_VALUES_ALLOWED,
        c if c.is_numeric() => number_must_be_rejected(site.meaning, c),
        Class::OutsideSet | Class::OutOfRangeId => true,
        _ => false,
    } && (!site.payload || LOG_PAYLOADS_MUST_BE_CHECKED)
        // The caller's settings record in a log header is any JSON.
        && !(site.payload && site.path.starts_with("header.settings"));
    match base.kind {
        Kind::Log => {
            let line = site.loc.line;
            let (range, value) = &base.lines[line];
            let new = json_doc::write(value, segs, &edit);
            let mut text = String::with_capacity(base.text.len() + 64);
            text.push_str(&base.text[..range.start]);
            text.push_str(&new);
            text.push_str(&base.text[range.end..]);
            case.input = text.into_bytes();
            case.line = Some(line + 1);
            case.what = format!("line {}: {}", line + 1, case.what);
        }
        _ => {
            let (_, value) = &base.lines[0];
            case.input = json_doc::write(value, segs, &edit).into_bytes();
        }
    }
}
