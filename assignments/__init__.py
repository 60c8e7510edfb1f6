"""The graded exercise sheets: an nbgrader course directory (see README.md)."""
