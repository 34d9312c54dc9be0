"""The network and how it learns: the growing MLP, its hand-written pass, adaptation and development."""
