"""Equation (17) of the skating-biped paper: the model, the live monitor, the comparison."""
