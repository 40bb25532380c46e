/*
 * sim/io/png.h — PNG files through libpng: 8-bit palette images (video memory
 * dumps) and 8-bit RGB images (multiplier output, dome and seam views).
 * Files are written whole or not at all (sim/io/atomic.h).
 *
 * Every err message begins with the file's path ("out/A.png: truncated"),
 * ready for cli_error("%s", err).
 */
#ifndef DOMEBLEND_SIM_PNG_H
#define DOMEBLEND_SIM_PNG_H

#include <stddef.h>
#include <stdint.h>

#include "hw/gc.h"

/* Writes an indexed PNG: w x h indices, PLTE = pal (256 entries). Returns 0,
 * or -1 with err (the file is then not created, an older one untouched). */
int pngio_write_indexed(const char *path, int w, int h, const uint8_t *idx,
                      const gc_rgb pal[256], char *err, size_t errlen);

/* Writes an RGB PNG from w*h*3 bytes. Same contract. */
int pngio_write_rgb(const char *path, int w, int h, const uint8_t *rgb,
                  char *err, size_t errlen);

/* An image read back. For an indexed file: idx (w*h) and pal (npal entries);
 * rgb NULL. For any other colour type: rgb (w*h*3, converted), idx NULL. */
typedef struct {
    int w, h;
    uint8_t *idx;
    gc_rgb pal[256];
    int npal;
    uint8_t *rgb;
} pngio_image;

/* Reads path. Returns 0; -1 on a bad or unreadable file (err says which),
 * *img then owning nothing. Refuses images over 16384 x 16384. */
int pngio_read(const char *path, pngio_image *img, char *err, size_t errlen);
void pngio_image_free(pngio_image *img);

#endif
