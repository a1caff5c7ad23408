//! Session store: create / open / prefix matching / checkpoints / listing.

use std::collections::BTreeSet;
use std::fs;
use std::time::{Duration, SystemTime};

use serde::{Deserialize, Serialize};
use wingbeat::session::{
    list_sessions, list_sessions_at, NewSession, Override, Session, SessionError, Status,
    CHECKPOINTS_DIR, MANIFEST_FILE, PROGRAM_VERSION,
};

fn spec(study: &str) -> NewSession {
    NewSession {
        name: String::new(),
        study: study.into(),
        bird: "pigeon".into(),
        overrides: vec![Override::new("wing.span", "0.7"), Override::new("a.b", "1")],
        shard: None,
        units: Vec::new(),
        provenance: None,
    }
}

#[test]
fn create_writes_a_pending_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sessions");
    let s = Session::create(&root, &spec("Cruise Flight")).unwrap();
    let id = s.id().to_owned();
    // YYYYMMDD-HHMMSS-cruise-flight-xxxx
    let parts: Vec<&str> = id.split('-').collect();
    assert_eq!(parts.len(), 5, "{id}");
    assert_eq!(parts[0].len(), 8);
    assert_eq!(parts[1].len(), 6);
    assert_eq!(&parts[2..4], ["cruise", "flight"]);
    assert!(parts[4].len() == 4 && u16::from_str_radix(parts[4], 16).is_ok());
    assert!(s.path().join(MANIFEST_FILE).is_file());

    let m = s.manifest().unwrap();
    assert_eq!(m.id, id);
    assert_eq!(m.name, id, "empty name defaults to the id");
    assert_eq!(m.study, "Cruise Flight");
    assert_eq!(m.status, Status::Pending);
    assert_eq!(m.program_version, PROGRAM_VERSION);
    assert_eq!(m.overrides[0], Override::new("wing.span", "0.7"));
    assert_eq!(m.created, m.updated);
    assert!(m.pid.is_none() && m.started.is_none());
    assert_eq!(
        s.effective_status(SystemTime::now()).unwrap(),
        Status::Pending
    );
}

#[test]
fn ids_are_unique_within_one_second() {
    let tmp = tempfile::tempdir().unwrap();
    let ids: BTreeSet<String> = (0..40)
        .map(|_| {
            Session::create(tmp.path(), &spec("s"))
                .unwrap()
                .id()
                .to_owned()
        })
        .collect();
    assert_eq!(ids.len(), 40);
}

#[test]
fn open_by_path_id_and_prefix() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let a = Session::create(root, &spec("alpha")).unwrap();
    let b = Session::create(root, &spec("beta")).unwrap();

    assert_eq!(Session::open(root, a.id()).unwrap(), a);
    assert_eq!(Session::open(root, a.path().to_str().unwrap()).unwrap(), a);
    assert_eq!(Session::open_path(b.path()).unwrap(), b);

    // A prefix that only one id has: everything up to the study name.
    let cut = a.id().len() - 5;
    assert_eq!(Session::open(root, &a.id()[..cut]).unwrap(), a);

    // A prefix both share (the date) is ambiguous, listing both.
    let err = Session::open(root, &a.id()[..8]).unwrap_err();
    match &err {
        SessionError::Ambiguous { candidates, .. } => {
            assert_eq!(candidates.len(), 2);
            assert!(candidates.contains(&a.id().to_owned()));
        }
        other => panic!("expected Ambiguous, got {other}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains(a.id()) && msg.contains(b.id()) && msg.contains("type more"),
        "{msg}"
    );

    // Not found lists what exists.
    let msg = Session::open(root, "nope").unwrap_err().to_string();
    assert!(msg.contains("nope") && msg.contains(a.id()), "{msg}");
    let empty = tmp.path().join("empty");
    let msg = Session::open(&empty, "x").unwrap_err().to_string();
    assert!(msg.contains("no sessions there yet"), "{msg}");

    // A directory that is not a session.
    let stray = root.join("stray");
    fs::create_dir(&stray).unwrap();
    let msg = Session::open(root, stray.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("stray") && msg.contains("manifest.json"),
        "{msg}"
    );
    assert!(Session::open(root, "  ").is_err());
}

#[derive(Serialize, Deserialize, Debug, PartialEq)]
struct Unit {
    cost: f64,
    params: Vec<f64>,
}

#[test]
fn checkpoints_round_trip_and_list() {
    let tmp = tempfile::tempdir().unwrap();
    let s = Session::create(tmp.path(), &spec("mesh")).unwrap();
    assert!(s.list_checkpoints().unwrap().is_empty());
    assert_eq!(s.read_checkpoint::<Unit>("p000-c0000").unwrap(), None);

    for (p, c) in [(3, 12), (0, 1), (3, 2)] {
        let key = format!("p{p:03}-c{c:04}");
        let unit = Unit {
            cost: f64::from(p * 100 + c),
            params: vec![0.5; c as usize],
        };
        s.write_checkpoint(&key, &unit).unwrap();
    }
    assert_eq!(
        s.list_checkpoints().unwrap(),
        ["p000-c0001", "p003-c0002", "p003-c0012"]
    );
    let u: Unit = s.read_checkpoint("p003-c0012").unwrap().unwrap();
    assert_eq!(
        u,
        Unit {
            cost: 312.0,
            params: vec![0.5; 12]
        }
    );
    assert_eq!(
        s.checkpoint_path("p003-c0012").unwrap(),
        s.path().join(CHECKPOINTS_DIR).join("p003-c0012.json")
    );
    // Overwriting a unit replaces it.
    s.write_checkpoint(
        "p000-c0001",
        &Unit {
            cost: -1.0,
            params: vec![],
        },
    )
    .unwrap();
    assert_eq!(
        s.read_checkpoint::<Unit>("p000-c0001")
            .unwrap()
            .unwrap()
            .cost,
        -1.0
    );
    // Only checkpoint files are listed.
    fs::write(s.checkpoint_dir().join("notes.txt"), "x").unwrap();
    fs::write(s.checkpoint_dir().join(".p9.json.tmp.1.1"), "{").unwrap();
    assert_eq!(s.list_checkpoints().unwrap().len(), 3);
    // Keys cannot escape the directory.
    let err = s.write_checkpoint("../evil", &1).unwrap_err().to_string();
    assert!(
        err.contains("checkpoint key") && err.contains("../evil"),
        "{err}"
    );
}

#[test]
fn results_rename_and_lifecycle() {
    let tmp = tempfile::tempdir().unwrap();
    let s = Session::create(tmp.path(), &spec("cruise")).unwrap();
    s.write_result("results", &vec![1.0, 2.0]).unwrap();
    assert_eq!(
        s.read_result::<Vec<f64>>("results").unwrap(),
        vec![1.0, 2.0]
    );
    assert!(s.path().join("results.json").is_file());
    assert!(
        s.write_result("manifest", &1).is_err(),
        "cannot clobber the manifest"
    );
    let err = s
        .read_result::<Vec<f64>>("missing")
        .unwrap_err()
        .to_string();
    assert!(err.contains("missing.json"), "{err}");

    let m = s.rename("  My cruise run ").unwrap();
    assert_eq!(m.name, "My cruise run");
    assert_eq!(m.id, s.id(), "id unchanged");
    assert!(s.rename("").is_err());

    let m = s.mark_started().unwrap();
    assert_eq!(m.status, Status::Running);
    assert_eq!(m.pid, Some(std::process::id()));
    assert!(m.started.is_some() && m.host.is_some());
    assert!(s.is_live().unwrap());
    assert_eq!(
        s.effective_status(SystemTime::now()).unwrap(),
        Status::Running
    );

    // Deleting is refused while the job (this process) runs.
    let err = s.clone().delete().unwrap_err();
    assert!(matches!(err, SessionError::Live { .. }), "{err}");
    assert!(err.to_string().contains("running job"));
    assert!(s.path().is_dir());

    let m = s.mark_ended(Status::Finished, Some("done".into())).unwrap();
    assert_eq!(m.status, Status::Finished);
    assert!(m.finished.is_some());
    assert!(!s.is_live().unwrap());
    let dir = s.path().to_path_buf();
    s.delete().unwrap();
    assert!(!dir.exists());
    assert!(
        fs::read_dir(tmp.path()).unwrap().next().is_none(),
        "no trash left"
    );
}

#[test]
fn dead_worker_shows_as_interrupted() {
    let tmp = tempfile::tempdir().unwrap();
    let s = Session::create(tmp.path(), &spec("cruise")).unwrap();
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    s.update_manifest(|m| {
        m.status = Status::Running;
        m.pid = Some(dead);
    })
    .unwrap();
    assert_eq!(
        s.effective_status(SystemTime::now()).unwrap(),
        Status::Interrupted
    );
    assert!(!s.is_live().unwrap());
    s.delete().unwrap();
}

#[test]
fn concurrent_manifest_updates_are_not_lost() {
    let tmp = tempfile::tempdir().unwrap();
    let s = Session::create(tmp.path(), &spec("cruise")).unwrap();
    std::thread::scope(|scope| {
        for t in 0..4 {
            let s = &s;
            scope.spawn(move || {
                for i in 0..25 {
                    s.update_manifest(|m| {
                        m.overrides
                            .push(Override::new(format!("t{t}"), i.to_string()))
                    })
                    .unwrap();
                }
            });
        }
    });
    assert_eq!(s.manifest().unwrap().overrides.len(), 2 + 100);
}

#[test]
fn listing_is_newest_first_and_reports_broken_sessions() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    assert!(list_sessions(&root.join("missing"))
        .unwrap()
        .sessions
        .is_empty());

    let old = Session::create(root, &spec("old")).unwrap();
    old.update_manifest(|m| m.created = "2001-01-01T00:00:00Z".into())
        .unwrap();
    let new = Session::create(root, &spec("new")).unwrap();
    let w = new.progress_writer(8, "mesh");
    w.add_done(3).unwrap();
    w.flush().unwrap();
    new.mark_started().unwrap();

    let broken = root.join("20000101-000000-broken-0000");
    fs::create_dir(&broken).unwrap();
    fs::write(broken.join(MANIFEST_FILE), "{ \"id\": ").unwrap();
    // A manifest-less directory is only reported once it is old.
    let bare = root.join("20000101-000000-bare-0000");
    fs::create_dir(&bare).unwrap();
    fs::create_dir(root.join(".hidden")).unwrap();

    let listing = list_sessions(root).unwrap();
    let ids: Vec<&str> = listing.sessions.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ids, [new.id(), old.id()]);
    let top = &listing.sessions[0];
    assert_eq!(top.status, Status::Running);
    assert_eq!(top.study, "new");
    assert_eq!(top.bird, "pigeon");
    assert_eq!(top.path, new.path());
    assert_eq!(top.progress.as_ref().unwrap().units_done, 3);
    assert_eq!(listing.sessions[1].status, Status::Pending);
    assert_eq!(listing.skipped.len(), 1);
    assert_eq!(listing.skipped[0].path, broken);
    assert!(listing.skipped[0].reason.contains("manifest.json"));

    let later = SystemTime::now() + Duration::from_secs(3600);
    let listing = list_sessions_at(root, later).unwrap();
    assert_eq!(listing.skipped.len(), 2);
    // An hour later the heartbeat is stale.
    assert_eq!(listing.sessions[0].status, Status::Interrupted);
    assert_eq!(listing.sessions[0].recorded_status, Status::Running);
}
