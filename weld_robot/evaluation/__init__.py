"""Candidates: path tables, the candidate record, objectives, and the evaluator that simulates them."""
