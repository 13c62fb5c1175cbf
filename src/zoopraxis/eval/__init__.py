"""Evaluations on real data: ordering, retrieval, extraction, in-betweens, motion models."""
