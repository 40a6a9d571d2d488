/*
 * schematic.h — the paper's Fig. 1, drawn with cairo: an N-story shear
 * building (floor masses m_i, story springs k_i and dashpots c_i) on a base
 * mass m_b that rests on the R-FBI isolator (a laminated rubber bearing,
 * k_b and c_b, in parallel with Teflon friction plates, mu'), with the
 * degrees of freedom y_i, y_b and the ground acceleration yg''.
 */
#ifndef SCHEMATIC_H
#define SCHEMATIC_H

#include <stddef.h>

/*
 * Draw the schematic for n_stories (1..12) into path_pdf at the size it is
 * printed, SCHEMATIC_WIDTH x SCHEMATIC_HEIGHT pt (9.7 x 10.6 cm; labels
 * 9.5 pt, subscripts 7.4 pt), and path_png (ARGB32, the same drawing at 150
 * pixels an inch).
 * Files are written under temporary names and renamed.
 * Errors: RFBI_EINVAL, RFBI_EIO (cairo could not write a file).
 */
int schematic_draw(size_t n_stories, const char *path_png, const char *path_pdf);

#define SCHEMATIC_WIDTH 275.0  /* pt */
#define SCHEMATIC_HEIGHT 300.0
#define SCHEMATIC_PNG_PPI 150.0 /* the PNG's pixels an inch, as the panels' */

#endif
