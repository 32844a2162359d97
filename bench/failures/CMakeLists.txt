# Where methods fail, and the soak (issues 7 and 8).
