/* Placeholder translation unit for a stage folder that has no sources yet. */
typedef int sp_empty_translation_unit;
