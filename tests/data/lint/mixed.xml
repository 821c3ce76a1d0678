<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="top">
      <Fallback name="pick">
        <AlwaysSuccess name="always"/>
        <Announce name="never_reached" text="hello"/>
      </Fallback>
      <Repeat num_cycles="twice">
        <ScriptCondition code="battery_ok"/>
      </Repeat>
      <SequenceStar>
        <AlwaysSuccess/>
      </SequenceStar>
    </Sequence>
  </BehaviorTree>
</root>
