"""What a tournament's results say: statistics, ratings, the report and its plots."""
