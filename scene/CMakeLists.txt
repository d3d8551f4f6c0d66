# The target scene (see issue 3).
