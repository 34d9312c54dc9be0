"""How examples are made and chosen: genetic operators, selection, creation, reachability, the committee, the lessons."""
