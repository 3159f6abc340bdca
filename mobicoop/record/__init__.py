"""What a run leaves behind: the result with its metrics, the verdicts, and where the numbers
came from (versions, commit).
"""
