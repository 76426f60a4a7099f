//! What practice mode saves: each exam topic's score (questions and marks)
//! and streak, each kind's record of marks and mistakes, its chosen
//! difficulty and kind, and the question on screen (by its seed, from which
//! it is drawn again). Not part of any link: a link reproduces a scene, not a
//! student's record.

use std::collections::BTreeMap;

use gfxlab_core::practice::{Difficulty, Kind, Topic, marking::MISTAKE_IDS};

/// A running score of one topic's questions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Score {
    /// Questions checked at least once, or whose working was shown.
    pub answered: u32,
    /// Questions answered all right before the working was shown.
    pub right: u32,
    /// Questions right at the first check, with no hint.
    pub clean: u32,
    /// Right answers in a row, now.
    pub streak: u32,
    /// The longest streak so far.
    pub best_streak: u32,
    /// Marks earned: each question's best check before its working was
    /// shown, by its kind's mark scheme.
    pub marks: u32,
    /// Marks the questions answered were worth.
    pub out_of: u32,
}

/// What one kind of question has come to so far: for the panel's "by
/// kind", which kinds go well and which mistakes come up most.
#[derive(Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KindHistory {
    /// Questions of the kind answered.
    pub answered: u32,
    /// Of them, answered all right.
    pub right: u32,
    /// Marks earned and the marks they were worth.
    pub marks: u32,
    pub out_of: u32,
    /// How many questions each mistake (by its id, such as `ray.b_sign`)
    /// was named in.
    pub mistakes: BTreeMap<String, u32>,
}

/// A question by what draws it again.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedQuestion {
    /// Its kind, as [`Kind::id`].
    pub kind: String,
    /// Its difficulty, as [`Difficulty::id`].
    pub difficulty: String,
    /// The seed it was drawn from.
    pub seed: u64,
}

/// One exam topic's practice.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TopicPractice {
    pub score: Score,
    /// The difficulty of the next question, as [`Difficulty::id`].
    pub difficulty: String,
    /// The kind of the next question ([`Kind::id`]), or any of the topic's.
    pub kind: Option<String>,
    /// The question on screen.
    pub question: Option<SavedQuestion>,
    /// Each kind's record (by [`Kind::id`]), cleared with the score.
    pub history: BTreeMap<String, KindHistory>,
}

impl Default for TopicPractice {
    fn default() -> Self {
        Self {
            score: Score::default(),
            difficulty: Difficulty::Exam.id().to_owned(),
            kind: None,
            question: None,
            history: BTreeMap::new(),
        }
    }
}

impl TopicPractice {
    /// Refuses an unknown difficulty or kind, or a kind of another topic.
    pub fn validate(&self, topic: Topic) -> Result<(), String> {
        let kind_of_topic = |id: &str| match Kind::from_id(id) {
            Some(kind) if kind.topic() == topic => Ok(()),
            Some(_) => Err(format!("{id} is not a question of topic {}", topic.id())),
            None => Err(format!("there is no kind of question called {id}")),
        };
        let difficulty = |id: &str| {
            Difficulty::from_id(id)
                .map(|_| ())
                .ok_or_else(|| format!("there is no difficulty called {id}"))
        };
        difficulty(&self.difficulty)?;
        if let Some(kind) = &self.kind {
            kind_of_topic(kind)?;
        }
        if let Some(q) = &self.question {
            kind_of_topic(&q.kind)?;
            difficulty(&q.difficulty)?;
        }
        for (kind, history) in &self.history {
            kind_of_topic(kind)?;
            if let Some(id) = history
                .mistakes
                .keys()
                .find(|id| !MISTAKE_IDS.contains(&id.as_str()))
            {
                return Err(format!("there is no mistake called {id}"));
            }
        }
        Ok(())
    }
}

/// Practice in all three exam topics.
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PracticeState {
    /// The practice panel is open (Ctrl+P).
    pub open: bool,
    pub ray: TopicPractice,
    pub sphere: TopicPractice,
    pub subdivision: TopicPractice,
}

impl PracticeState {
    /// The practice of `topic`.
    pub fn of(&self, topic: Topic) -> &TopicPractice {
        match topic {
            Topic::Ray => &self.ray,
            Topic::Sphere => &self.sphere,
            Topic::Subdivision => &self.subdivision,
        }
    }

    /// The practice of `topic`, to change.
    pub fn of_mut(&mut self, topic: Topic) -> &mut TopicPractice {
        match topic {
            Topic::Ray => &mut self.ray,
            Topic::Sphere => &mut self.sphere,
            Topic::Subdivision => &mut self.subdivision,
        }
    }

    /// Refuses what the panel would not offer.
    pub fn validate(&self) -> Result<(), String> {
        for topic in Topic::ALL {
            self.of(topic)
                .validate(topic)
                .map_err(|e| format!("practice ({}): {e}", topic.id()))?;
        }
        Ok(())
    }
}
