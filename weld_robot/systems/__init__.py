"""Drake systems of the candidate diagram: thin shells over the numpy core."""
