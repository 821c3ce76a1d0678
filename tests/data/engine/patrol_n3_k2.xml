<root BTCPP_format="4" main_tree_to_execute="Patrol">
  <BehaviorTree ID="Patrol">
    <ReactiveSequence name="root">
        <Sequence name="sensing">
          <ForceSuccess><Sensor1 name="sensor_1"/></ForceSuccess>
          <ForceSuccess><Sensor2 name="sensor_2"/></ForceSuccess>
        </Sequence>
      <Fallback name="mission">
        <Parallel name="watch" success_count="1" failure_count="1">
          <Inverter name="wait_face">
            <KeepRunningUntilFailure>
              <Inverter><FaceSeen name="face_seen"/></Inverter>
            </KeepRunningUntilFailure>
          </Inverter>
          <ForceFailure name="navigation">
            <Sequence name="route">
              <Undock name="undock"/>
              <GoTo name="goto_1"/>
              <GoTo name="goto_2"/>
              <GoTo name="goto_3"/>
            </Sequence>
          </ForceFailure>
        </Parallel>
        <Dock name="dock"/>
      </Fallback>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="FaceSeen"/>
    <Action ID="Undock"/>
    <Action ID="GoTo"/>
    <Action ID="Dock"/>
    <Condition ID="Sensor1"/>
    <Condition ID="Sensor2"/>
  </TreeNodesModel>
</root>
