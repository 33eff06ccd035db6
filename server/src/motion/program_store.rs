//! The programs kept in the configuration (`[[programs]]`): the one store. Whatever wrote them — the text
//! editor, the step editor, a script, or the server itself when it read the `[[sequences]]` of an older
//! configuration (`config::sequences`) — they are listed, saved, run and deleted alike.

use super::error::{invalid, MotionError};
use super::program::Programs;
use crate::config::{valid_program_name, SavedProgram};
use cablebot_app::wire::{ListedProgram, Said};
use cablebot_shared::reactive::compile;

impl Programs {
    /// Every saved program, in the order they were saved.
    pub fn list(&self) -> Vec<ListedProgram> {
        self.handle
            .config()
            .get()
            .programs
            .into_iter()
            .map(|p| ListedProgram {
                name: p.name,
                source: p.source,
            })
            .collect()
    }

    /// The saved program `name`.
    pub(super) fn saved(&self, name: &str) -> Result<SavedProgram, MotionError> {
        self.handle
            .config()
            .get()
            .programs
            .into_iter()
            .find(|p| p.name == name)
            .ok_or_else(|| MotionError::NotFound {
                field: "name".into(),
                said: Said::NoProgram { name: name.into() },
            })
    }

    /// Saves a program (replacing one of the same name) once it compiles and every motion it names can be
    /// carried out (targets in the workspace, saved positions and coils that exist).
    pub fn save(&self, program: SavedProgram) -> Result<SavedProgram, MotionError> {
        if !valid_program_name(&program.name) {
            return Err(invalid("name", Said::ProgramName));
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
        self.saved(name)?;
        self.handle
            .config()
            .update(|config| config.programs.retain(|p| p.name != name))?;
        Ok(())
    }
}
