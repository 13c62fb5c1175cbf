"""Evaluations on real data: ordering, retrieval."""
