"""What several test modules share: a page without a browser
(:mod:`.fakepage`), the list of widgets (:mod:`.widgets`), the exercises'
precision rule (:mod:`.exercise_precision`)."""
