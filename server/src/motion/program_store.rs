//! Programs kept in the configuration (`[[programs]]`) beside the sequences, and every stored sequence offered
//! as a program too — written in the configuration's language — so a class that built sequences finds them in
//! the Programs editor. The sequences themselves stay as they are, with their own API.

use super::error::{invalid, MotionError};
use super::program::Programs;
use crate::config::{valid_program_name, Language, SavedProgram};
use cablebot_app::sequence_program::program_source;
use cablebot_app::wire::{ListedProgram, Said};
use cablebot_shared::reactive::{compile, Lang};

impl Programs {
    /// Every saved program, then every sequence written as a program (unless a saved program has its name).
    pub fn list(&self) -> Vec<ListedProgram> {
        let config = self.handle.config().get();
        let lang = match config.language {
            Language::En => Lang::En,
            Language::Fr => Lang::Fr,
        };
        let saved = config.programs.iter().map(|p| ListedProgram {
            name: p.name.clone(),
            source: p.source.clone(),
            from_sequence: false,
        });
        let sequences = config
            .sequences
            .iter()
            .filter(|s| !config.programs.iter().any(|p| p.name == s.name))
            .map(|s| ListedProgram {
                name: s.name.clone(),
                source: program_source(s, lang),
                from_sequence: true,
            });
        saved.chain(sequences).collect()
    }

    /// Saves a program (replacing one of the same name) once it compiles and every motion it names can be
    /// carried out (targets in the workspace, saved positions and coils that exist).
    pub fn save(&self, program: SavedProgram) -> Result<SavedProgram, MotionError> {
        if !valid_program_name(&program.name) {
            return Err(invalid("name", Said::SequenceName));
        }
        let checked =
            compile(&program.source).map_err(|diagnostics| invalid("source", Said::ProgramInvalid { diagnostics }))?;
        self.check_motions(&checked)?;
        self.handle.config().update(
            |config| match config.programs.iter_mut().find(|p| p.name == program.name) {
                Some(old) => *old = program.clone(),
                None => config.programs.push(program.clone()),
            },
        )?;
        Ok(program)
    }

    pub fn delete(&self, name: &str) -> Result<(), MotionError> {
        if !self.handle.config().get().programs.iter().any(|p| p.name == name) {
            return Err(MotionError::NotFound {
                field: "name".into(),
                said: Said::NoProgram { name: name.into() },
            });
        }
        self.handle
            .config()
            .update(|config| config.programs.retain(|p| p.name != name))?;
        Ok(())
    }
}
