//! The three example programs a teacher can load, in English and in French. Their points fit the default
//! robot (the 3 m × 3 m square, home at (1.5, 1.5, 1.0)).

use super::lang::Lang;

/// One example in both languages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Example {
    /// A stable identifier (`square_tour`, …) for the app's translated title.
    pub id: &'static str,
    /// The English program.
    pub en: &'static str,
    /// The French program.
    pub fr: &'static str,
}

impl Example {
    /// The program in `lang`.
    pub fn source(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::En => self.en,
            Lang::Fr => self.fr,
        }
    }
}

/// Round the square until someone presses the red button, then go home.
pub const SQUARE_TOUR: Example = Example {
    id: "square_tour",
    en: r#"# Go round the square, until someone presses the red button.
abort {
  loop {
    move to (1.2, 1.2, 1.0)
    move to (1.8, 1.2, 1.0)
    move to (1.8, 1.8, 1.0)
    move to (1.2, 1.8, 1.0)
  }
} when button red then {
  # The line in progress brakes at once; then back home.
  move to (1.5, 1.5, 1.0)
}
"#,
    fr: r#"# Faire le tour du carré, jusqu'à ce que quelqu'un appuie sur le bouton rouge.
interrompre {
  boucle {
    aller à (1.2, 1.2, 1.0)
    aller à (1.8, 1.2, 1.0)
    aller à (1.8, 1.8, 1.0)
    aller à (1.2, 1.8, 1.0)
  }
} quand bouton rouge puis {
  # Le trajet en cours freine aussitôt ; puis retour à la maison.
  aller à (1.5, 1.5, 1.0)
}
"#,
};

/// Every bump: stop, wait 2 s, and go on.
pub const BUMP_AND_GO_ON: Example = Example {
    id: "bump_and_go_on",
    en: r#"# Go back and forth; every time the platform is bumped, stop, wait 2 s, and go on.
loop {
  abort {
    loop {
      move to (1.2, 1.5, 1.0)
      move to (1.8, 1.5, 1.0)
    }
  } when bump then {
    emit resting
    wait 2 s
  }
}
"#,
    fr: r#"# Faire des allers-retours ; à chaque choc sur la plateforme, s'arrêter, attendre 2 s, et repartir.
boucle {
  interrompre {
    boucle {
      aller à (1.2, 1.5, 1.0)
      aller à (1.8, 1.5, 1.0)
    }
  } quand choc puis {
    émettre repos
    attendre 2 s
  }
}
"#,
};

/// A move and a countdown at the same time.
pub const COUNTDOWN: Example = Example {
    id: "countdown",
    en: r#"# Move while counting down the seconds, both at once.
par {
  move to (1.5, 1.5, 0.6)
} and {
  emit three
  wait 1 s
  emit two
  wait 1 s
  emit one
  wait 1 s
  emit zero
}
"#,
    fr: r#"# Se déplacer en comptant les secondes à rebours, les deux à la fois.
en parallèle {
  aller à (1.5, 1.5, 0.6)
} et {
  émettre trois
  attendre 1 s
  émettre deux
  attendre 1 s
  émettre un
  attendre 1 s
  émettre zéro
}
"#,
};

/// All three, in the order the page lists them.
pub const EXAMPLES: [Example; 3] = [SQUARE_TOUR, BUMP_AND_GO_ON, COUNTDOWN];
