//! The example programs a teacher can load, in English and in French: three of the robot's own, then the
//! textbook ones a class meets first (ABRO, the seat belt, the runner, a stopwatch, three bumps then home).
//! Their points fit the default robot (the 3 m × 3 m square, home at (1.5, 1.5, 1.0)); `go "home"` is not used,
//! since a fresh robot has no saved position.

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

/// Berry's ABRO: wait for the buttons a and b, in any order, then emit o and move; r starts it all again.
pub const ABRO: Example = Example {
    id: "abro",
    en: r#"# ABRO: wait for the buttons a and b, in any order; then say o and move.
# The button r starts it all again, whatever has been pressed.
loop {
  par { await button a } and { await button b }
  emit o
  move to (1.5, 1.5, 0.8)
  move to (1.5, 1.5, 1.0)
} each button r
"#,
    fr: r#"# ABRO : attendre les boutons a et b, dans n'importe quel ordre ; puis dire o et bouger.
# Le bouton r fait tout recommencer, quoi qu'on ait appuyé.
boucle {
  en parallèle { attendre bouton a } et { attendre bouton b }
  émettre o
  aller à (1.5, 1.5, 0.8)
  aller à (1.5, 1.5, 1.0)
} chaque bouton r
"#,
};

/// Berry's seat-belt controller: the key on, the belt not fastened within 5 s: the alarm, 10 s at most.
pub const SEAT_BELT: Example = Example {
    id: "seat_belt",
    en: r#"# The seat belt: each time the key is turned on, if the belt is not fastened
# within 5 s, sound the alarm for 10 s at most. Fastening the belt or turning
# the key off stops everything.
every button key_on {
  abort {
    abort {
      wait 5 s
      abort { sustain alarm } when 10 s
    } when button belt
  } when button key_off
}
"#,
    fr: r#"# La ceinture : chaque fois qu'on met le contact, si la ceinture n'est pas
# attachée dans les 5 s, sonner l'alarme 10 s au plus. Attacher la ceinture
# ou couper le contact arrête tout.
chaque bouton contact {
  interrompre {
    interrompre {
      attendre 5 s
      interrompre { maintenir alarme } quand 10 s
    } quand bouton ceinture
  } quand bouton coupé
}
"#,
};

/// Berry's runner: laps round the square, counted; after three, home to rest. Every bump is a step.
pub const RUNNER: Example = Example {
    id: "runner",
    en: r#"# The runner (Berry's primer): each morning, run round the square and count
# the laps; after 3 laps, go home and rest. Every bump is a step.
every button morning {
  trap tired {
    par {
      var laps = 0
      loop {
        move to (1.2, 1.2, 1.0)
        move to (1.8, 1.2, 1.0)
        move to (1.8, 1.8, 1.0)
        move to (1.2, 1.8, 1.0)
        laps = laps + 1
        emit lap(laps)
      }
    } and {
      await 3 lap
      exit tired
    } and {
      every bump { emit step }
    }
  }
  move to (1.5, 1.5, 1.0)
  emit rest
}
"#,
    fr: r#"# Le coureur (d'après Berry) : chaque matin, courir autour du carré en comptant
# les tours ; après 3 tours, rentrer se reposer. Chaque choc est un pas.
chaque bouton matin {
  piège fatigué {
    en parallèle {
      variable tours = 0
      boucle {
        aller à (1.2, 1.2, 1.0)
        aller à (1.8, 1.2, 1.0)
        aller à (1.8, 1.8, 1.0)
        aller à (1.2, 1.8, 1.0)
        tours = tours + 1
        émettre tour(tours)
      }
    } et {
      attendre 3 tour
      sortir fatigué
    } et {
      chaque choc { émettre pas }
    }
  }
  aller à (1.5, 1.5, 1.0)
  émettre repos
}
"#,
};

/// A stopwatch: start, stop and lap buttons; the time is a valued signal, every tenth of a second.
pub const STOPWATCH: Example = Example {
    id: "stopwatch",
    en: r#"# A stopwatch: start and stop count the time (the signal time, in seconds);
# lap shows the time it is at, without stopping.
par {
  var tenths = 0
  emit time(0)
  loop {
    await button start
    abort {
      every 100 ms {
        tenths = tenths + 1
        emit time(tenths / 10)
      }
    } when button stop
  }
} and {
  every button lap { emit lap_time(?time) }
}
"#,
    fr: r#"# Un chronomètre : départ et stop comptent le temps (le signal temps, en secondes) ;
# intermédiaire montre le temps où il en est, sans l'arrêter.
en parallèle {
  variable dixièmes = 0
  émettre temps(0)
  boucle {
    attendre bouton départ
    interrompre {
      chaque 100 ms {
        dixièmes = dixièmes + 1
        émettre temps(dixièmes / 10)
      }
    } quand bouton stop
  }
} et {
  chaque bouton intermédiaire { émettre temps_tour(?temps) }
}
"#,
};

/// Count three bumps while going back and forth, then go home.
pub const THREE_BUMPS: Example = Example {
    id: "three_bumps",
    en: r#"# Go back and forth; count the bumps (the signal count); at the third, go home.
trap done {
  par {
    abort {
      loop {
        move to (1.2, 1.5, 1.0)
        move to (1.8, 1.5, 1.0)
      }
    } when 3 bump
    move to (1.5, 1.5, 1.0)
    exit done
  } and {
    var n = 0
    every bump {
      n = n + 1
      emit count(n)
    }
  }
}
"#,
    fr: r#"# Faire des allers-retours ; compter les chocs (le signal compte) ; au troisième, rentrer.
piège fini {
  en parallèle {
    interrompre {
      boucle {
        aller à (1.2, 1.5, 1.0)
        aller à (1.8, 1.5, 1.0)
      }
    } quand 3 choc
    aller à (1.5, 1.5, 1.0)
    sortir fini
  } et {
    variable n = 0
    chaque choc {
      n = n + 1
      émettre compte(n)
    }
  }
}
"#,
};

/// All of them, in the order the page lists them.
pub const EXAMPLES: [Example; 8] = [
    SQUARE_TOUR,
    BUMP_AND_GO_ON,
    COUNTDOWN,
    ABRO,
    SEAT_BELT,
    RUNNER,
    STOPWATCH,
    THREE_BUMPS,
];
