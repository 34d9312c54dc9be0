"""The network and how it learns: the growing MLP and the ensemble of them, its hand-written pass, adaptation and development."""
