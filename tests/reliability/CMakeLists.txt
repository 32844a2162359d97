# reliability tests: filled in by its issue-8 work.
