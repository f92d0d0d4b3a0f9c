//! `search.asl` as a component, its goals posted by a scenario.

profeta_sdk::export_strategy!(hostile_search::strategy);
