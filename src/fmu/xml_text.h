/* Text written into XML and XHTML by the build-time generators. */
#ifndef XML_TEXT_H
#define XML_TEXT_H

#include <stdio.h>

/* text with &, <, > and " escaped */
void write_escaped(FILE *out, const char *text);

#endif
