//! The launch form: the `--set` overrides of a preset of any kind
//! (optimisation study, scan, wake study), validated as they are typed with
//! the same code `wingbeat run` uses ([`preset::any::build`]), so a value the
//! form accepts is one the CLI accepts and a bad value is explained in the
//! field before anything starts. The fields themselves are built in
//! `launch_fields`; the form is drawn by `launch_view`.

use super::launch_fields::{check_one, check_shards, fields_of, plan};
pub use super::launch_fields::{Field, FieldKind};
use crate::preset;
use crate::study::{AnyStudy, StudyKind};
use crate::tui::effect::Effect;
use crate::tui::keys::Action;
use crate::tui::overlay::{MessageKind, Reply};

/// The launch form of one study preset.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchForm {
    /// The preset.
    pub study: String,
    /// What kind of preset it is.
    pub kind: StudyKind,
    /// Its description.
    pub description: String,
    /// Its thesis section.
    pub thesis: String,
    /// The fields, in order.
    pub fields: Vec<Field>,
    /// The selected field.
    pub selected: usize,
    /// An error of the whole form (fields valid one by one, inconsistent together).
    pub form_error: Option<String>,
    /// What will run (e.g. `64 starts × 1 point`), when the form is valid.
    pub plan: Option<String>,
    /// A launch is under way (waiting for the CLI to answer).
    pub launching: bool,
    /// Why the last launch failed.
    pub launch_error: Option<String>,
}

impl LaunchForm {
    /// The form for the preset `study` of any kind, filled with the
    /// preset's values.
    pub fn new(study: &str) -> Result<LaunchForm, String> {
        let (spec, _) = preset::any::build(study, None, &[]).map_err(|e| e.to_string())?;
        let fields = fields_of(&spec);
        let (name, description, thesis) = match &spec {
            AnyStudy::Optimise(s) => (&s.name, &s.description, &s.thesis),
            AnyStudy::Scan(s) => (&s.name, &s.description, &s.thesis),
            AnyStudy::Wake(s) => (&s.name, &s.description, &s.thesis),
        };
        let mut form = LaunchForm {
            study: name.clone(),
            kind: spec.kind(),
            description: description.clone(),
            thesis: thesis.clone(),
            fields,
            selected: 0,
            form_error: None,
            plan: None,
            launching: false,
            launch_error: None,
        };
        form.validate();
        Ok(form)
    }
}

impl LaunchForm {
    /// Offer "submit to SLURM": a field for the number of shards, 0 (run
    /// here, the default) or N (a job array of N shards and a merge job).
    pub fn offer_slurm(&mut self) {
        if self.kind != StudyKind::Optimise
            || self.fields.iter().any(|f| f.kind == FieldKind::SlurmShards)
        {
            return;
        }
        self.fields.push(Field {
            kind: FieldKind::SlurmShards,
            label: "SLURM shards".into(),
            default: "0".into(),
            value: "0".into(),
            error: None,
            help: "0 runs here; N submits a SLURM job array of N shards and a merge job (`wingbeat slurm --shards N --submit`)"
                .into(),
            optional: false,
        });
        self.validate();
    }

    /// The number of SLURM shards to submit, if the form submits to SLURM.
    pub fn slurm_shards(&self) -> Option<usize> {
        let f = self
            .fields
            .iter()
            .find(|f| f.kind == FieldKind::SlurmShards)?;
        f.value.trim().parse().ok().filter(|n| *n > 0)
    }

    /// The overrides the form adds to the preset, in field order.
    pub fn sets(&self) -> Vec<String> {
        self.fields.iter().filter_map(Field::set).collect()
    }

    /// True when nothing is refused.
    pub fn is_valid(&self) -> bool {
        self.form_error.is_none() && self.fields.iter().all(|f| f.error.is_none())
    }

    /// Checks every field alone against the preset, then all together.
    pub fn validate(&mut self) {
        let study = self.study.clone();
        for f in &mut self.fields {
            f.error = if f.value.trim().is_empty() && !f.optional {
                Some("empty: type a value (the preset's is shown in the help)".into())
            } else if f.kind == FieldKind::SlurmShards {
                check_shards(&f.value, usize::MAX)
            } else {
                f.set().and_then(|set| check_one(&study, f, &set))
            };
        }
        self.form_error = None;
        self.plan = None;
        if self.fields.iter().any(|f| f.error.is_some()) {
            return;
        }
        match preset::any::build(&study, None, &self.sets()) {
            Ok((spec, _)) => {
                self.plan = Some(plan(&spec));
                if let AnyStudy::Optimise(spec) = &spec {
                    let units = crate::study::run::search_units(spec).len();
                    let shards = self
                        .fields
                        .iter_mut()
                        .find(|f| f.kind == FieldKind::SlurmShards);
                    if let Some(f) = shards {
                        f.error = check_shards(&f.value, units);
                        if f.error.is_some() {
                            self.plan = None;
                        }
                    }
                }
            }
            Err(e) => self.form_error = Some(e.to_string()),
        }
    }

    /// The selected field.
    pub fn current(&mut self) -> &mut Field {
        &mut self.fields[self.selected]
    }

    /// Types a character into the selected field.
    pub fn type_char(&mut self, c: char) {
        self.current().value.push(c);
        self.launch_error = None;
        self.validate();
    }

    /// Erases the last character of the selected field.
    pub fn backspace(&mut self) {
        self.current().value.pop();
        self.launch_error = None;
        self.validate();
    }

    /// Clears the selected field.
    pub fn clear(&mut self) {
        self.current().value.clear();
        self.launch_error = None;
        self.validate();
    }

    /// On the bird field, picks the previous (`-1`) or next (`+1`) built-in
    /// bird (the thesis's birds, then the species library lightest to
    /// heaviest, docs/species.md §7), wrapping; a typed bird (a file, or
    /// measurements `mass:KG,span:M,area:M2`) steps to the first or last.
    pub fn choose_bird(&mut self, delta: isize) {
        if self.current().kind != FieldKind::Key("bird".into()) {
            return;
        }
        let names: Vec<&str> = preset::bird::BUILT_IN.iter().map(|(n, _)| *n).collect();
        let n = names.len() as isize;
        let at = names.iter().position(|b| *b == self.current().value.trim());
        let next = match at {
            Some(i) => (i as isize + delta).rem_euclid(n),
            None if delta > 0 => 0,
            None => n - 1,
        };
        self.current().value = names[next as usize].to_string();
        self.launch_error = None;
        self.validate();
    }

    /// Handles a key: `↑↓` field, typing, `←→` the bird, `Enter` launches when every field
    /// is valid (the job is the runtime's to start; the form stays open,
    /// launching, until it answers).
    pub fn on_key(&mut self, action: Option<Action>, typed: Option<char>) -> Reply {
        match (action, typed) {
            (Some(Action::Back), _) => return Reply::Close,
            (Some(Action::Up), _) => self.step(-1),
            (Some(Action::Down), _) => self.step(1),
            (Some(Action::Backspace), _) => self.backspace(),
            (Some(Action::ClearField), _) => self.clear(),
            (Some(Action::ChoicePrev), _) => self.choose_bird(-1),
            (Some(Action::ChoiceNext), _) => self.choose_bird(1),
            (Some(Action::Open), _) => return self.launch(),
            (_, Some(c)) => self.type_char(c),
            _ => {}
        }
        Reply::Stay
    }

    fn launch(&mut self) -> Reply {
        if self.launching {
            return Reply::Stay;
        }
        if !self.is_valid() {
            return Reply::Note(
                "nothing launched: fix the fields marked ✗ first".into(),
                MessageKind::Error,
            );
        }
        self.launching = true;
        self.launch_error = None;
        Reply::Start(match self.slurm_shards() {
            Some(shards) => Effect::SubmitSlurm {
                study: self.study.clone(),
                sets: self.sets(),
                shards,
            },
            None => Effect::Launch {
                study: self.study.clone(),
                sets: self.sets(),
            },
        })
    }

    /// Selects the previous (`-1`) or next (`+1`) field, wrapping.
    pub fn step(&mut self, delta: isize) {
        let n = self.fields.len() as isize;
        self.selected = (self.selected as isize + delta).rem_euclid(n) as usize;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Variable;

    #[test]
    fn defaults_make_no_overrides_and_are_valid() {
        for (_, name, _, _) in preset::any::list() {
            let f = LaunchForm::new(&name).unwrap();
            assert!(f.sets().is_empty(), "{name}: {:?}", f.sets());
            assert!(f.is_valid(), "{name}: {:?}", f.form_error);
        }
    }

    #[test]
    fn bad_value_is_explained_in_its_field() {
        let mut f = LaunchForm::new("min-power-cruise").unwrap();
        f.selected = 2; // mesh points
        f.clear();
        f.type_char('0');
        let e = f.fields[2].error.clone().unwrap();
        assert!(e.contains("mesh.points_per_variable"), "{e}");
        assert!(!f.is_valid());
        f.backspace();
        f.type_char('2');
        assert!(f.is_valid());
        assert_eq!(f.sets(), ["mesh.points_per_variable=2"]);
        assert_eq!(f.plan.as_deref(), Some("64 starts × 1 point"));
    }

    #[test]
    fn variables_free_or_fix() {
        let mut f = LaunchForm::new("min-power-cruise").unwrap();
        let i = f
            .fields
            .iter()
            .position(|x| x.kind == FieldKind::Variable(Variable::ElevationDeg))
            .unwrap();
        f.selected = i;
        f.clear();
        for c in "55".chars() {
            f.type_char(c);
        }
        assert_eq!(f.sets(), ["fixed.elevation_deg=55"]);
        f.clear();
        for c in "10:80".chars() {
            f.type_char(c);
        }
        assert_eq!(f.sets(), ["bounds.elevation_deg=10:80"]);
        assert!(f.is_valid());
    }

    #[test]
    fn scan_and_wake_forms_take_their_own_keys() {
        let mut f = LaunchForm::new("pronation-scan").unwrap();
        assert_eq!(f.kind, StudyKind::Scan);
        let i = f
            .fields
            .iter()
            .position(|x| x.label == "kinematics.frequency_hz")
            .unwrap();
        f.selected = i;
        for c in "55".chars() {
            f.type_char(c);
        }
        assert!(f.is_valid(), "{:?}", f.fields[i].error);
        assert_eq!(f.sets(), ["kinematics.frequency_hz=55"]);
        f.clear();
        f.type_char('-');
        assert!(f.fields[i].error.is_some(), "a bare minus is not a number");
        let mut w = LaunchForm::new("wake-glide").unwrap();
        assert_eq!(w.kind, StudyKind::Wake);
        let i = w
            .fields
            .iter()
            .position(|x| x.label == "wake.beats")
            .unwrap();
        w.selected = i;
        w.type_char('0');
        let e = w.fields[i].error.clone().unwrap();
        assert!(e.contains("beats"), "{e}");
        w.backspace();
        w.type_char('2');
        assert!(w.is_valid());
        assert_eq!(w.sets(), ["wake.beats=2"]);
    }

    #[test]
    fn slurm_shards_are_offered_on_request_and_checked() {
        let mut f = LaunchForm::new("min-power-cruise").unwrap();
        assert_eq!(f.slurm_shards(), None);
        f.offer_slurm();
        let i = f.fields.len() - 1;
        assert_eq!(f.fields[i].kind, FieldKind::SlurmShards);
        assert_eq!(f.slurm_shards(), None, "0 runs here");
        f.selected = i;
        f.clear();
        f.type_char('4');
        assert!(f.is_valid());
        assert_eq!(f.slurm_shards(), Some(4));
        assert!(f.sets().is_empty(), "the shard count is not a --set");
        // 4^6 = 4096 starts = 64 units: 65 shards are too many.
        f.clear();
        for c in "65".chars() {
            f.type_char(c);
        }
        let e = f.fields[i].error.clone().unwrap();
        assert!(e.contains("1 ≤ shards ≤ 64"), "{e}");
    }

    #[test]
    fn the_bird_is_picked_from_the_library_or_typed_as_measurements() {
        let mut f = LaunchForm::new("min-power-cruise").unwrap();
        assert_eq!(f.fields[0].value, "pigeon");
        f.on_key(Some(Action::ChoiceNext), None);
        assert_eq!(f.fields[0].value, "hummingbird");
        f.on_key(Some(Action::ChoicePrev), None);
        f.on_key(Some(Action::ChoicePrev), None);
        assert_eq!(f.fields[0].value, "whooper-swan", "wraps to the heaviest");
        assert!(f.is_valid());
        assert_eq!(f.sets(), ["bird=whooper-swan"]);
        f.clear();
        for c in "mass:0.3,span:0.62,area:0.06".chars() {
            f.type_char(c);
        }
        assert!(f.is_valid(), "{:?}", f.fields[0].error);
        assert_eq!(f.sets(), ["bird=mass:0.3,span:0.62,area:0.06"]);
        f.on_key(Some(Action::ChoiceNext), None);
        assert_eq!(
            f.fields[0].value, "pigeon",
            "a typed bird steps to the first"
        );
        // ←→ pick only on the bird field.
        f.selected = 2;
        let before = f.fields[2].value.clone();
        f.on_key(Some(Action::ChoiceNext), None);
        assert_eq!(f.fields[2].value, before);
    }

    #[test]
    fn bad_bird_is_refused() {
        let mut f = LaunchForm::new("min-power-cruise").unwrap();
        f.clear();
        for c in "mass:900".chars() {
            f.type_char(c);
        }
        assert!(f.fields[0].error.is_some());
    }
}
