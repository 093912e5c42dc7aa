just a sentence, not a scenario
