//! Every program in docs/REACTIVE.md (its code blocks without a language tag) compiles without warnings: the
//! documentation cannot drift from the language.

use cablebot_shared::reactive::compile;

#[test]
fn every_program_in_the_documentation_compiles() {
    let doc = include_str!("../../docs/REACTIVE.md");
    let mut programs = Vec::new();
    let mut current: Option<String> = None;
    for line in doc.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```") => current = Some(String::new()),
            (Some(program), "```") => {
                programs.push(std::mem::take(program));
                current = None;
            }
            (None, fence) if fence.starts_with("```") => current = Some("skip".into()),
            (Some(program), text) if program != "skip" => {
                program.push_str(text);
                program.push('\n');
            }
            _ => {}
        }
    }
    let programs: Vec<String> = programs.into_iter().filter(|p| p != "skip").collect();
    assert!(programs.len() >= 20, "found only {} programs", programs.len());
    for program in &programs {
        let checked = compile(program).unwrap_or_else(|e| panic!("{program}\n{e:?}"));
        assert!(checked.warnings().is_empty(), "{program}\n{:?}", checked.warnings());
    }
}
