/*
 * fx_crc32.h — CRC-32 of IEEE 802.3 / zlib / PNG (reflected polynomial 0xEDB88320, initial
 * value and final XOR 0xFFFFFFFF): fx_crc32(0, "123456789", 9) == 0xCBF43926.
 * Table driven (a 1 KiB const table in flash): one load, one shift and two XORs per byte.
 * Shared by the asset loader (fx_asset) and the serial link.
 */
#ifndef FIXEL_FX_CRC32_H
#define FIXEL_FX_CRC32_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Continues a CRC: crc is the value returned for the bytes before (0 to start), exactly
 * like zlib's crc32(crc, data, size), so a message can be checksummed in pieces. */
uint32_t fx_crc32(uint32_t crc, const void *data, size_t size);

#ifdef __cplusplus
}
#endif

#endif
