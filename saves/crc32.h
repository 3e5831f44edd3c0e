/*
 * saves/crc32.h - the CRC-32 of zlib, PNG and gzip (reflected polynomial
 * 0xEDB88320), which the session file's last line carries: a file cut
 * short or damaged on the way is caught, and any zlib can check it.
 */
#ifndef SAVE_CRC32_H
#define SAVE_CRC32_H

#include <stddef.h>
#include <stdint.h>

/* The CRC of data, going on from crc (0 to start): crc32(crc32(0, a), b)
 * is the CRC of a and b one after the other. */
uint32_t crc32_update(uint32_t crc, const void *data, size_t len);

#endif
