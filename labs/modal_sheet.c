/*
 * labs/modal_sheet.c - STUB, to be written: the lab sheet.
 */
#include "modal.h"

const char modal_sheet[] = "The modal bench's lab sheet is to be written.\n";
