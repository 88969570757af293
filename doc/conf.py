# Sphinx configuration for the PDFRAC pages: `sphinx-build -b html doc doc/_build/html`.
# The pages follow LAMMPS's doc/src conventions; links to LAMMPS commands point at
# docs.lammps.org.
project = "PDFRAC"
master_doc = "index"
extensions = ["sphinx.ext.mathjax"]
exclude_patterns = ["_build", "w_ratio_table.rst", "j_integral_study.rst", "lamina_qbar_table_seed.rst"]    # included
html_theme = "alabaster"



def setup(app):
    # LAMMPS's own doc build has a LAMMPS lexer; plain text is enough here
    from pygments.lexers.special import TextLexer

    app.add_lexer("LAMMPS", TextLexer)
