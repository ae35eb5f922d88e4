"""Small games with known answers that validate the learners (§2.3, §2.4)."""
